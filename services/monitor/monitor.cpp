#include "monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "gyrocosim/config/json.hpp"
#include "gyrocosim/dds/command_line.hpp"
#include "gyrocosim/dds/observer_reader.hpp"
#include "gyrocosim/dds/session.hpp"
#include "gyrocosim/dds/topics.hpp"

namespace gyrocosim::monitor {

namespace {

using federation::Role;
using federation::State;

constexpr double kDeg = 180.0 / 3.14159265358979323846;
constexpr std::size_t kMaxRuns = 64;        // runs kept at once (those gone are forgotten first)
constexpr std::size_t kMaxMembers = 16;     // per run: four roles and any second instances
constexpr std::size_t kMaxWarned = 1024;    // senders remembered as reported
constexpr std::size_t kMaxEvents = 500;     // per run; later ones are counted, not kept
constexpr std::size_t kMaxShaded = 200;     // intervals outside the certificate sent to the page
constexpr double kSilentAfter_s = 3.0;      // members re-announce every 1.25 s or more often
constexpr double kGoneAfter_s = 10.0;       // a run whose members all went quiet
constexpr double kRateWindow_s = 2.0;       // the real-time factor: over the last seconds
const char* const kStatusTopic = dds::kStatusTopic;
const char* const kRecordsTopic = dds::TopicTraits<msg::RecordBatch>::name;
const char* const kColumns =
    "[\"t\",\"alpha\",\"beta\",\"gamma\",\"delta\",\"m_zeta\",\"m_xstar\",\"m_z\",\"m_y1\",\"lat\",\"lon\","
    "\"speed\",\"course\"]";

using dds::format;
using dds::hex_id;

// Plotted values: 7 digits are more than a plot shows, and keep the frames small.
std::string num(double v) { return std::isfinite(v) ? format("%.7g", v) : std::string("null"); }
std::string num_or_null(double v, bool known) { return known ? num(v) : std::string("null"); }

std::string point_json(const Point& p) {
  std::string out = "[";
  for (std::size_t i = 0; i < p.size(); ++i) out += (i ? "," : "") + num(p[i]);
  return out + "]";
}

// program@host:pid, as the members say it; anything else is shown whole as the program.
void split_instance(const std::string& instance, std::string& program, std::string& host, std::string& pid) {
  const std::size_t at = instance.find('@');
  const std::size_t colon = instance.rfind(':');
  if (at == std::string::npos || colon == std::string::npos || colon < at) {
    program = instance;
    return;
  }
  program = instance.substr(0, at);
  host = instance.substr(at + 1, colon - at - 1);
  pid = instance.substr(colon + 1);
}

}  // namespace

std::string wire_json(const std::string& text) { return config::json_quote(federation::escaped(text)); }

std::string usage() {
  return "usage: gyro-monitor [--domain N] [--run-id ID] [--listen HOST:PORT] [--scenario FILE] [--profile FILE]\n"
         "                    [--assets DIR] [--duration S]\n"
         "       gyro-monitor --run DIR [--listen HOST:PORT]\n"
         "  A web page of running co-simulations (an observer: it reads status and records, writes\n"
         "  nothing): members, progress, real-time factor, plots, track, stability certificate, events.\n"
         "  --listen: default 127.0.0.1:8080 (port 0: any free port). --scenario: the run's file, for the\n"
         "  live stability certificate. --run DIR: a finished run directory on the same page.";
}

bool listens_on_all_interfaces(const std::string& host) { return host == "0.0.0.0" || host == "::" || host.empty(); }

Options parse_options(int argc, char** argv) {
  using dds::value_of;
  Options o;
  bool live_option = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--domain") {
      o.domain = static_cast<int>(dds::parse_integer(arg, value_of(argc, argv, i), 0, 232));
      live_option = true;
    } else if (arg == "--run-id") {
      o.run_id = dds::parse_run_id(value_of(argc, argv, i));
      live_option = true;
    } else if (arg == "--listen") {
      const std::string v = value_of(argc, argv, i);
      const std::size_t colon = v.rfind(':');
      if (colon == std::string::npos || colon == 0) {
        throw std::invalid_argument("--listen " + federation::escaped(v) + ": expected HOST:PORT (e.g. 127.0.0.1:8080)");
      }
      o.host = v.substr(0, colon);
      o.port = static_cast<int>(dds::parse_integer("--listen port", v.substr(colon + 1), 0, 65535));
    } else if (arg == "--run") {
      o.run_dir = value_of(argc, argv, i);
    } else if (arg == "--scenario") {
      o.scenario = value_of(argc, argv, i);
      live_option = true;
    } else if (arg == "--assets") {
      o.assets = value_of(argc, argv, i);
    } else if (arg == "--profile") {
      o.profile = value_of(argc, argv, i);
      live_option = true;
    } else if (arg == "--duration") {
      o.duration_s = dds::parse_seconds(arg, value_of(argc, argv, i));
    } else if (arg == "-h" || arg == "--help") {
      o.help = true;
    } else {
      throw std::invalid_argument("unknown argument '" + federation::escaped(arg) + "'");
    }
  }
  if (!o.run_dir.empty() && live_option) {
    throw std::invalid_argument("--run DIR shows a finished run: --domain, --run-id, --scenario, --profile do not apply");
  }
  return o;
}

Monitor::Monitor(const Options& options, std::unique_ptr<config::Scenario> scenario, std::uint64_t scenario_hash)
    : options_(options), scenario_(std::move(scenario)), scenario_hash_(scenario_hash) {
  if (scenario_ && stability::CertificateTracker(*scenario_).certificate().applies) {
    const config::Scenario& s = *scenario_;
    section2_ = std::make_unique<stability::Section2>(s.gyrosphere.params, s.correction.gains, s.earth, s.stability.s,
                                                      s.gyrosphere.model);
  }
}

Monitor::Run* Monitor::run_for(std::uint64_t run_id, double create_at_s) {
  auto found = runs_.find(run_id);
  if (found != runs_.end()) return &found->second;
  if (create_at_s < 0) return nullptr;
  if (runs_.size() >= kMaxRuns) {  // make room: forget the runs that are gone
    for (auto it = runs_.begin(); it != runs_.end();) {
      bool gone = true;
      for (const Member& m : it->second.members) gone = gone && create_at_s - m.heard_s > kGoneAfter_s;
      it = gone ? runs_.erase(it) : ++it;
    }
    if (runs_.size() >= kMaxRuns) return nullptr;
  }
  Run& run = runs_[run_id];
  run.first_seen_s = create_at_s;
  return &run;
}

void Monitor::bad(const char* topic, const federation::WriterId& writer, const std::string& what) {
  ++bad_samples_;
  if (warned_.size() >= kMaxWarned || !warned_.insert(writer.bytes).second) return;
  std::string guid;
  for (std::uint8_t b : writer.bytes) guid += format("%02x", b);
  std::cerr << "gyro-monitor: warning: topic '" << topic << "': ignored a sample of writer " << guid << ": " << what
            << " (reported once per sender)\n"
            << std::flush;
}

void Monitor::event(Run& run, double now_s, const std::string& kind, const std::string& text) {
  if (run.events.size() >= kMaxEvents) {
    ++run.events_dropped;
    return;
  }
  run.events.push_back(Event{now_s - run.first_seen_s, run.step >= 0 ? run.t_s : -1, kind, text});
}

void Monitor::start_certificate(Run& run) {
  if (run.certificate || !run.certificate_unknown.empty() || run.recorded) return;
  if (!scenario_) {
    run.certificate_unknown = "no scenario file given (gyro-monitor --scenario FILE)";
  } else if (run.scenario_hash != scenario_hash_) {
    run.certificate_unknown = "this run's scenario is not " + scenario_->source + " (another scenario hash)";
  } else {
    run.certificate = std::make_unique<stability::CertificateTracker>(*scenario_);
  }
}

void Monitor::on_status(const federation::WireStatus& wire, const federation::WriterId& writer, double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (options_.run_id && wire.run_id != *options_.run_id) return;  // another run on the domain: not watched
  Run* known = run_for(wire.run_id, -1);
  if (known == nullptr && wire.steps < 0) return bad(kStatusTopic, writer, "steps " + std::to_string(wire.steps));
  const federation::Checked checked = federation::check_status(wire, known ? known->steps : wire.steps);
  if (!checked.status) return bad(kStatusTopic, writer, checked.error);
  const federation::Status& s = *checked.status;
  Run* run = known ? known : run_for(s.run_id, now_s);
  if (run == nullptr) return bad(kStatusTopic, writer, "run " + hex_id(s.run_id) + ": too many runs on this domain");
  if (run->steps < 0) {
    run->steps = s.steps;
    run->stride = std::max<std::int64_t>(1, (s.steps + static_cast<std::int64_t>(kMaxPoints)) /
                                                static_cast<std::int64_t>(kMaxPoints));
  }
  if (run->scenario_hash == 0) run->scenario_hash = s.scenario_hash;
  start_certificate(*run);
  Member* member = nullptr;
  for (Member& m : run->members) {
    if (m.writer == writer) member = &m;
  }
  const std::string who = std::string(federation::role_name(s.role)) + " (" + s.instance + ")";
  if (member == nullptr) {
    if (run->members.size() >= kMaxMembers) return bad(kStatusTopic, writer, "too many members in one run");
    run->members.push_back(Member{s, writer, now_s, false});
    member = &run->members.back();
    event(*run, now_s, "member", who + " joined: " + federation::state_name(s.state));
  } else if (member->status.state != s.state &&
             (s.state == State::done || s.state == State::finished || s.state == State::failed ||
              s.state == State::stopped)) {
    event(*run, now_s, s.state == State::failed ? "failure" : s.state == State::stopped ? "stop" : "state",
          who + " " + federation::state_name(s.state) + (s.message.empty() ? "" : ": " + s.message));
  }
  if (member->silent) event(*run, now_s, "member", who + " heard again");
  if (s.role == Role::logger && s.state == State::finished && member->status.state != State::finished) {
    event(*run, now_s, "end", "the run completed (the logger wrote its files)");
  }
  member->status = s;
  member->heard_s = now_s;
  member->silent = false;
}

void Monitor::add_step(Run& run, std::int64_t step, const msg::Record& r) {
  run.step = step;
  run.t_s = static_cast<double>(step) * static_cast<double>(run.dt_ns) / 1e9;
  run.latest = Point{run.t_s,
                     r.truth_alpha() * kDeg,
                     r.truth_beta() * kDeg,
                     r.truth_gamma() * kDeg,
                     r.truth_delta() * kDeg,
                     r.torque_m_zeta(),
                     r.torque_m_xstar(),
                     r.torque_m_z(),
                     r.torque_m_y1(),
                     r.vehicle_lat() * kDeg,
                     r.vehicle_lon() * kDeg,
                     r.vehicle_speed(),
                     r.vehicle_course() * kDeg};
  if (step % run.stride == 0 || step == run.steps) run.points.push_back(run.latest);
}

void Monitor::on_records(const msg::RecordBatch& batch, const federation::WriterId& writer, double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (options_.run_id && batch.run_id() != *options_.run_id) return;
  Run* run = run_for(batch.run_id(), -1);
  if (run == nullptr || run->recorded) return;  // no member heard yet: the run's last step is not known
  const std::string error = dds::record_batch_error(batch, run->steps, run->dt_ns);
  if (!error.empty()) return bad(kRecordsTopic, writer, error);
  if (batch.step() > 0) run->dt_ns = batch.t_ns() / batch.step();
  // Without dt (a first batch from step 0) only step 0's time is known.
  const std::size_t usable = run->dt_ns > 0 ? batch.records().size() : 1;
  const msg::Record* newest = nullptr;
  for (std::size_t i = 0; i < usable; ++i) {
    const std::int64_t step = batch.step() + static_cast<std::int64_t>(i);
    if (step <= run->step) continue;  // best effort: a repeat, never a step back
    const msg::Record& r = batch.records()[i];
    add_step(*run, step, r);
    newest = &r;
    if (!run->certificate) continue;
    const std::int64_t before = run->certificate->certificate().steps_outside;
    run->certificate->add(run->t_s, dds::from_msg(r).vehicle);
    const bool outside = run->certificate->certificate().steps_outside > before;
    if (outside != run->outside_now) {
      event(*run, now_s, "certificate",
            outside ? "left the certified region (2.19)" : "back inside the certified region (2.19)");
    }
    run->outside_now = outside;
  }
  if (newest && run->certificate && section2_) {
    // The newest step's margins (one evaluation per batch, about 52 ns).
    const model::VehicleState v = dds::from_msg(*newest).vehicle;
    run->margins_now = stability::evaluate_point(*section2_, v.lat, v.vn, v.ve).q;
  }
}

void Monitor::tick(double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [id, run] : runs_) {
    if (run.recorded) continue;
    for (Member& m : run.members) {
      const bool ended = m.status.state == State::finished || m.status.state == State::failed ||
                         m.status.state == State::stopped || m.status.state == State::done;
      if (!m.silent && !ended && now_s - m.heard_s > kSilentAfter_s) {
        m.silent = true;
        event(run, now_s, "lost",
              std::string(federation::role_name(m.status.role)) + " (" + m.status.instance + ") silent for " +
                  format("%.0f", kSilentAfter_s) + " s: lost?");
      }
    }
    if (run.step < 0) continue;
    run.rate.emplace_back(now_s, run.t_s);
    while (run.rate.size() > 2 && now_s - run.rate[1].first >= kRateWindow_s) run.rate.pop_front();
    const auto& [wall0, t0] = run.rate.front();
    if (now_s - wall0 >= 0.5) run.rtf = (run.t_s - t0) / (now_s - wall0);
  }
}

std::string Monitor::status_of(const Run& run) {
  if (run.recorded) return "recorded";
  bool running = run.step >= 0, stopped = false;
  for (const Member& m : run.members) {
    if (m.status.state == State::failed) return "failed";
    if (m.status.role == Role::logger && m.status.state == State::finished) return "completed";
    stopped = stopped || m.status.state == State::stopped;
    running = running || m.status.state == State::running || m.status.state == State::done;
  }
  return stopped ? "stopped" : running ? "running" : "starting";
}

std::string Monitor::run_json(std::uint64_t id, const Run& run, double now_s) const {
  const double dt_s = static_cast<double>(run.dt_ns) / 1e9;
  const double duration_s = static_cast<double>(run.steps) * dt_s;
  const bool timed = run.dt_ns > 0 && run.step >= 0;
  const bool rate = run.rtf > 0 && timed;
  std::string o = "{\"id\":\"" + hex_id(id) + "\",\"status\":\"" + status_of(run) + "\",\"steps\":" +
                  std::to_string(run.steps) + ",\"step\":" + std::to_string(run.step) +
                  ",\"dt_s\":" + num_or_null(dt_s, run.dt_ns > 0) + ",\"t_s\":" + num_or_null(run.t_s, timed) +
                  ",\"duration_s\":" + num_or_null(duration_s, run.dt_ns > 0) +
                  ",\"progress\":" + num_or_null(run.steps > 0 ? static_cast<double>(run.step) / static_cast<double>(run.steps) : 0, run.step >= 0) +
                  ",\"rtf\":" + num_or_null(run.rtf, rate) +
                  ",\"eta_s\":" + num_or_null((duration_s - run.t_s) / run.rtf, rate) +
                  ",\"elapsed_s\":" + num_or_null(now_s - run.first_seen_s, !run.recorded) +
                  ",\"stride\":" + std::to_string(run.stride) + ",\"events_dropped\":" +
                  std::to_string(run.events_dropped) + ",\"latest\":" +
                  (run.step >= 0 ? point_json(run.latest) : std::string("null")) + ",\"members\":[";
  // The loop is where the plant's records are; the trajectory runs ahead of it (a negative
  // lag) and every member's own step is as old as its last re-announcement.
  std::int64_t loop = run.step;
  for (const Member& m : run.members) {
    if (m.status.role == Role::plant) loop = std::max(loop, m.status.step);
  }
  for (std::size_t i = 0; i < run.members.size(); ++i) {
    const Member& m = run.members[i];
    std::string program, host, pid;
    split_instance(m.status.instance, program, host, pid);
    o += (i ? "," : "");
    o += "{\"role\":\"" + std::string(federation::role_name(m.status.role)) + "\",\"program\":" + wire_json(program) +
         ",\"host\":" + wire_json(host) + ",\"pid\":" + wire_json(pid) + ",\"state\":\"" +
         federation::state_name(m.status.state) + "\",\"step\":" + std::to_string(m.status.step) +
         ",\"lag\":" + (loop >= 0 && m.status.step >= 0 ? std::to_string(loop - m.status.step) : std::string("null")) +
         ",\"heard_s_ago\":" + num(now_s - m.heard_s) + ",\"silent\":" + (m.silent ? "true" : "false") +
         ",\"message\":" + wire_json(m.status.message) + "}";
  }
  o += "],\"certificate\":";
  if (run.certificate) {
    const stability::Certificate& c = run.certificate->certificate();
    o += stability::certificate_json(c);
    o += ",\"certificate_now\":";
    if (c.applies && c.steps_evaluated > 0) {
      o += std::string("{\"inside\":") + (run.outside_now ? "false" : "true") + ",\"a11\":" + num(run.margins_now[0]) +
           ",\"delta\":" + num(run.margins_now[1]) + ",\"a33_star\":" +
           num_or_null(run.margins_now[2], !c.single_rotor) + ",\"delta_star\":" +
           num_or_null(run.margins_now[3], !c.single_rotor) + "}";
    } else {
      o += "null";
    }
    o += ",\"certificate_why\":" + config::json_quote(c.not_covered) + ",\"outside\":[";
    for (std::size_t i = 0; i < c.outside.size() && i < kMaxShaded; ++i) {
      o += (i ? "," : "") + std::string("[") + num(c.outside[i].from_t_s) + "," + num(c.outside[i].to_t_s) + "]";
    }
    o += "]";
  } else {
    o += "null,\"certificate_now\":null,\"certificate_why\":" + config::json_quote(run.certificate_unknown) +
         ",\"outside\":[]";
  }
  o += ",\"summary\":" + (run.recorded ? config::json_quote(run.summary) : std::string("null")) + "}";
  return o;
}

std::string Monitor::runs_json_locked(double now_s) const {
  std::string o = "[";
  bool first = true;
  for (const auto& [id, run] : runs_) {
    o += (first ? "" : ",");
    first = false;
    o += "{\"id\":\"" + hex_id(id) + "\",\"status\":\"" + status_of(run) + "\",\"step\":" + std::to_string(run.step) +
         ",\"steps\":" + std::to_string(run.steps) + ",\"members\":" + std::to_string(run.members.size()) +
         ",\"seen_s_ago\":" + num(now_s - run.first_seen_s) + "}";
  }
  return o + "]";
}

std::string Monitor::runs_json(double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  return runs_json_locked(now_s);
}

std::uint64_t Monitor::bad_samples() {
  std::lock_guard<std::mutex> lock(mutex_);
  return bad_samples_;
}

std::string Monitor::frame(Cursor& cursor, const std::uint64_t* select, double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<std::uint64_t> want;
  if (select) {
    want = *select;
  } else if (options_.run_id) {
    want = options_.run_id;
  } else if (runs_.size() == 1) {
    want = runs_.begin()->first;
  }
  const Run* run = nullptr;
  if (want) {
    auto found = runs_.find(*want);
    if (found != runs_.end()) run = &found->second;
  }
  // A page that sees a run for the first time, or whose history was replaced, gets all of it.
  const bool reset = !cursor.started || (run && (cursor.run_id != want || cursor.generation != run->generation));
  if (reset) {
    cursor = Cursor{};
    cursor.started = true;
  }
  std::string o = std::string("{\"mode\":\"") + (options_.run_dir.empty() ? "live" : "recorded") +
                  "\",\"domain\":" + std::to_string(options_.domain) + ",\"run_dir\":" + config::json_quote(options_.run_dir) + ",\"reset\":" + (reset ? "true" : "false") +
                  ",\"columns\":" + kColumns + ",\"runs\":" + runs_json_locked(now_s) + ",\"run\":";
  if (run == nullptr) return o + "null,\"points\":[],\"events\":[]}";
  cursor.run_id = want;
  cursor.generation = run->generation;
  o += run_json(*want, *run, now_s) + ",\"points\":[";
  for (std::size_t i = cursor.points; i < run->points.size(); ++i) {
    o += (i > cursor.points ? "," : "") + point_json(run->points[i]);
  }
  cursor.points = run->points.size();
  o += "],\"events\":[";
  for (std::size_t i = cursor.events; i < run->events.size(); ++i) {
    const Event& e = run->events[i];
    o += (i > cursor.events ? "," : "") + std::string("{\"wall_s\":") + num(e.wall_s) +
         ",\"t_s\":" + num_or_null(e.t_s, e.t_s >= 0) + ",\"kind\":\"" + e.kind + "\",\"text\":" + wire_json(e.text) +
         "}";
  }
  cursor.events = run->events.size();
  return o + "]}";
}

}  // namespace gyrocosim::monitor
