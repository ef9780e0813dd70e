#include "tap.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "gyrocosim/dds/command_line.hpp"
#include "gyrocosim/dds/observer_reader.hpp"
#include "gyrocosim/dds/session.hpp"
#include "gyrocosim/dds/topics.hpp"

namespace gyrocosim::tap {

namespace {

using dds::parse_integer;
using dds::parse_run_id;
using dds::parse_seconds;
using dds::value_of;

using federation::Role;
using federation::State;

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxRuns = 64;         // list mode: runs kept at once
constexpr std::size_t kMaxMembers = 16;      // per run (four roles, and any second instances)
constexpr std::size_t kMaxWarned = 1024;     // senders remembered as reported
constexpr double kSilentAfter_s = 3.0;       // members re-announce every 1.25 s or more often
constexpr double kGoneAfter_s = 10.0;        // list mode: a run whose members all went quiet
const char* const kStatusTopicName = dds::kStatusTopic;
const char* const kRecordsTopicName = dds::TopicTraits<msg::RecordBatch>::name;

using dds::format;
using dds::hex_id;

std::string guid(const federation::WriterId& writer) {
  std::string text;
  for (std::uint8_t b : writer.bytes) text += format("%02x", b);
  return text;
}

// A CSV field: quoted, quotes doubled (the text is already printable ASCII).
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string usage() {
  return "usage: gyro-tap [--domain N] [--run-id ID] [--every N] [--csv] [--topic status] [--profile FILE]"
         " [--duration S]\n"
         "  Watches a co-simulation without taking part: with --run-id, its members, step, simulated time,\n"
         "  real-time factor and alpha..delta once per second (--every N: every N steps), until its logger\n"
         "  says FINISHED; without, the runs on the domain. --topic status: every status sample.";
}

Options parse_options(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--domain") {
      options.domain = static_cast<int>(parse_integer(arg, value_of(argc, argv, i), 0, 232));
    } else if (arg == "--run-id") {
      options.run_id = parse_run_id(value_of(argc, argv, i));
    } else if (arg == "--every") {
      options.every = parse_integer(arg, value_of(argc, argv, i), 1, std::numeric_limits<std::int32_t>::max());
    } else if (arg == "--csv") {
      options.csv = true;
    } else if (arg == "--topic") {
      const std::string topic = value_of(argc, argv, i);
      if (topic != "status") throw std::invalid_argument("--topic " + topic + ": expected status");
      options.status_topic = true;
    } else if (arg == "--profile") {
      options.profile = value_of(argc, argv, i);
    } else if (arg == "--duration") {
      options.duration_s = parse_seconds(arg, value_of(argc, argv, i));
    } else if (arg == "-h" || arg == "--help") {
      options.help = true;
    } else {
      throw std::invalid_argument("unknown argument '" + federation::escaped(arg) + "'");
    }
  }
  if (options.every > 0 && !options.run_id) throw std::invalid_argument("--every needs --run-id");
  return options;
}


Tap::Tap(const Options& options, std::ostream& out, std::ostream& err) : options_(options), out_(out), err_(err) {}

bool Tap::gone(const Run& run, double now_s) {
  for (const Member& m : run.members) {
    if (now_s - m.heard_s <= kGoneAfter_s) return false;
  }
  return true;
}

Tap::Run* Tap::run_for(std::uint64_t run_id, double create_at_s) {
  auto found = runs_.find(run_id);
  if (found != runs_.end()) return &found->second;
  if (create_at_s < 0) return nullptr;
  if (runs_.size() >= kMaxRuns) {  // make room: forget the runs that are gone
    for (auto it = runs_.begin(); it != runs_.end();) it = gone(it->second, create_at_s) ? runs_.erase(it) : ++it;
    if (runs_.size() >= kMaxRuns) return nullptr;
  }
  return &runs_[run_id];
}

std::string Tap::sender_name(const federation::WriterId& writer) const {
  for (const auto& [id, run] : runs_) {
    for (const Member& m : run.members) {
      if (m.writer.same_participant(writer)) return m.status.instance + " (writer " + guid(writer) + ")";
    }
  }
  return "writer " + guid(writer);
}

void Tap::bad(const char* topic, const federation::WriterId& writer, const std::string& sender,
              const std::string& what) {
  ++bad_samples_;
  if (warned_.size() >= kMaxWarned || !warned_.insert(writer.bytes).second) return;
  err_ << "gyro-tap: warning: topic '" << topic << "': ignored a sample of " << sender << ": " << what
       << " (reported once per sender)\n"
       << std::flush;
}

void Tap::on_status(const msg::Status& sample, const federation::WriterId& writer, double now_s) {
  const federation::WireStatus wire = dds::from_msg(sample);
  std::string sender = sender_name(writer);
  if (wire.instance.size() <= federation::kInstanceMax && sender.rfind("writer ", 0) == 0) {
    sender += " (says it is '" + federation::escaped(wire.instance) + "')";
  }
  if (options_.run_id && wire.run_id != *options_.run_id) {
    return bad(kStatusTopicName, writer, sender,
               "run id " + hex_id(wire.run_id) + " (this tap watches run " + hex_id(*options_.run_id) + ")");
  }
  Run* known = run_for(wire.run_id);
  if (known == nullptr && wire.steps < 0) {
    return bad(kStatusTopicName, writer, sender, "steps " + std::to_string(wire.steps) + " (a run has steps >= 0)");
  }
  const federation::Checked checked = federation::check_status(wire, known ? known->steps : wire.steps);
  if (!checked.status) return bad(kStatusTopicName, writer, sender, checked.error);
  const federation::Status& s = *checked.status;
  Run* run = known ? known : run_for(s.run_id, now_s);
  if (run == nullptr) {
    return bad(kStatusTopicName, writer, sender, "run " + hex_id(s.run_id) + ": already " +
                                                     std::to_string(kMaxRuns) + " runs on this domain");
  }
  run->steps = s.steps;
  Member* member = nullptr;
  for (Member& m : run->members) {
    if (m.writer == writer) member = &m;
  }
  if (member == nullptr) {
    if (run->members.size() >= kMaxMembers) {
      return bad(kStatusTopicName, writer, sender,
                 "run " + hex_id(s.run_id) + " already has " + std::to_string(kMaxMembers) + " members");
    }
    run->members.push_back(Member{s, writer, now_s});
    member = &run->members.back();
  }
  member->status = s;
  member->heard_s = now_s;
  if (options_.status_topic) print_status(s, now_s);
  // The final report waits for tick(): the last records may be taken after this sample.
  if (options_.run_id && s.role == Role::logger && s.state == State::finished) finish_pending_ = !finished_;
}

void Tap::on_records(const msg::RecordBatch& batch, const federation::WriterId& writer, double now_s) {
  if (options_.run_id && batch.run_id() != *options_.run_id) {
    return bad(kRecordsTopicName, writer, sender_name(writer),
               "run id " + hex_id(batch.run_id()) + " (this tap watches run " + hex_id(*options_.run_id) + ")");
  }
  Run* run = run_for(batch.run_id());
  if (run == nullptr) return;  // no member of it heard yet: its last step is not known
  const std::string error = dds::record_batch_error(batch, run->steps, run->dt_ns);
  if (!error.empty()) return bad(kRecordsTopicName, writer, sender_name(writer), error);
  if (batch.step() > 0) run->dt_ns = batch.t_ns() / batch.step();
  // Without dt (a first batch from step 0) only step 0's time is known.
  const std::size_t usable = run->dt_ns > 0 ? batch.records().size() : 1;
  for (std::size_t i = 0; i < usable; ++i) {
    const msg::Record& r = batch.records()[i];
    Latest& at = run->latest;
    at.step = batch.step() + static_cast<std::int64_t>(i);
    at.t_s = (static_cast<double>(batch.t_ns()) + static_cast<double>(i) * static_cast<double>(run->dt_ns)) / 1e9;
    at.angles[0] = r.truth_alpha();
    at.angles[1] = r.truth_beta();
    at.angles[2] = r.truth_gamma();
    at.angles[3] = r.truth_delta();
    if (options_.every > 0 && at.step % options_.every == 0 && at.step >= run->next_every &&
        !options_.status_topic) {
      report(batch.run_id(), *run, at, now_s);
      run->next_every = at.step + options_.every;
    }
  }
}

void Tap::tick(double now_s) {
  if (finish_pending_) {
    finish_pending_ = false;
    finished_ = true;
    Run* run = run_for(*options_.run_id);
    if (!options_.status_topic) report(*options_.run_id, *run, run->latest, now_s);
    return;
  }
  if (now_s < next_report_s_ || finished_) return;
  while (next_report_s_ <= now_s) next_report_s_ += 1.0;
  for (auto& [id, run] : runs_) {
    if (run.latest.step < 0) continue;
    if (run.rate_wall_s >= 0 && now_s > run.rate_wall_s) {
      run.rtf = (run.latest.t_s - run.rate_t_s) / (now_s - run.rate_wall_s);
    }
    run.rate_wall_s = now_s;
    run.rate_t_s = run.latest.t_s;
  }
  if (options_.status_topic) return;
  if (!options_.run_id) return list(now_s);
  if (options_.every > 0) return;
  Run* run = run_for(*options_.run_id);
  if (run != nullptr) {
    report(*options_.run_id, *run, run->latest, now_s);
  } else if (options_.csv) {
    Run none;
    report(*options_.run_id, none, none.latest, now_s);
  } else {
    out_ << format("[%7.1f s] run %s: no member seen yet\n", now_s, hex_id(*options_.run_id).c_str()) << std::flush;
  }
}

void Tap::header() {
  if (header_done_ || !options_.csv) return;
  header_done_ = true;
  if (options_.status_topic) {
    out_ << "wall_s,run_id,role,state,step,steps,instance,message\n";
  } else if (!options_.run_id) {
    out_ << "wall_s,run_id,members,step,steps,states\n";
  } else {
    out_ << "wall_s,run_id,step,t_s,rtf,alpha_deg,beta_deg,gamma_deg,delta_deg";
    for (Role role : federation::kLoopRoles) {
      out_ << "," << federation::role_name(role) << "," << federation::role_name(role) << "_step";
    }
    out_ << "\n";
  }
}

void Tap::report(std::uint64_t run_id, Run& run, const Latest& at, double now_s) {
  header();
  const bool have = at.step >= 0;
  if (options_.csv) {
    out_ << format("%.3f,%s,", now_s, hex_id(run_id).c_str());
    if (have) {
      out_ << at.step << format(",%.10g,", at.t_s) << (run.rtf >= 0 ? format("%.4g", run.rtf) : "");
      for (double a : at.angles) out_ << format(",%.10g", a * 180.0 / kPi);
    } else {
      out_ << ",,,,,,";
    }
    for (Role role : federation::kLoopRoles) {
      const Member* newest = nullptr;
      for (const Member& m : run.members) {
        if (m.status.role == role && (newest == nullptr || m.heard_s >= newest->heard_s)) newest = &m;
      }
      if (newest) {
        out_ << "," << federation::state_name(newest->status.state) << "," << newest->status.step;
      } else {
        out_ << ",,";
      }
    }
    out_ << "\n" << std::flush;
    return;
  }
  out_ << format("[%7.1f s] run %s  ", now_s, hex_id(run_id).c_str());
  if (have) {
    out_ << format("step %lld of %lld  t = %.3f s  real-time factor ", static_cast<long long>(at.step),
                   static_cast<long long>(run.steps), at.t_s)
         << (run.rtf >= 0 ? format("%.1f", run.rtf) : std::string("-")) << "\n"
         << format("            alpha %.6f  beta %.6f  gamma %.6f  delta %.6f deg\n", at.angles[0] * 180.0 / kPi,
                   at.angles[1] * 180.0 / kPi, at.angles[2] * 180.0 / kPi, at.angles[3] * 180.0 / kPi);
  } else {
    out_ << "no records yet\n";
  }
  for (Role role : federation::kLoopRoles) {
    bool seen = false;
    for (const Member& m : run.members) {
      if (m.status.role != role) continue;
      seen = true;
      out_ << format("            %-10s  %-8s  step %7lld  %s", federation::role_name(role),
                     federation::state_name(m.status.state), static_cast<long long>(m.status.step),
                     m.status.instance.c_str());
      if (now_s - m.heard_s > kSilentAfter_s) out_ << format("  (silent for %.1f s)", now_s - m.heard_s);
      if (!m.status.message.empty()) out_ << "  " << federation::escaped(m.status.message);
      out_ << "\n";
    }
    if (!seen) out_ << format("            %-10s  (not seen)\n", federation::role_name(role));
  }
  out_ << std::flush;
}

void Tap::list(double now_s) {
  header();
  std::size_t shown = 0;
  std::string lines;
  for (const auto& [id, run] : runs_) {
    if (gone(run, now_s)) continue;
    std::string states;
    std::vector<const Member*> by_role;
    for (const Member& m : run.members) by_role.push_back(&m);
    std::stable_sort(by_role.begin(), by_role.end(),
                     [](const Member* a, const Member* b) { return a->status.role < b->status.role; });
    for (const Member* member : by_role) {
      const Member& m = *member;
      states += (states.empty() ? "" : options_.csv ? ";" : ", ");
      states += std::string(federation::role_name(m.status.role)) + (options_.csv ? ":" : " ") +
                federation::state_name(m.status.state);
    }
    ++shown;
    const std::string step = run.latest.step >= 0 ? std::to_string(run.latest.step) : "";
    if (options_.csv) {
      lines += format("%.3f,%s,%zu,", now_s, hex_id(id).c_str(), run.members.size()) + step + "," +
               std::to_string(run.steps) + "," + states + "\n";
    } else {
      lines += "  run " + hex_id(id) + "  step " + (step.empty() ? "-" : step) + " of " + std::to_string(run.steps) +
               "  members " + std::to_string(run.members.size()) + ": " + states + "\n";
    }
  }
  if (!options_.csv) out_ << format("[%7.1f s] %zu run(s) on domain %d\n", now_s, shown, options_.domain);
  out_ << lines << std::flush;
}

void Tap::print_status(const federation::Status& s, double now_s) {
  header();
  const std::string message = federation::escaped(s.message);
  if (options_.csv) {
    out_ << format("%.3f,%s,%s,%s,%lld,%lld,", now_s, hex_id(s.run_id).c_str(), federation::role_name(s.role),
                   federation::state_name(s.state), static_cast<long long>(s.step), static_cast<long long>(s.steps))
         << quoted(s.instance) << "," << quoted(message) << "\n"
         << std::flush;
    return;
  }
  out_ << format("[%7.1f s] run %s  %-10s  %-8s  step %lld of %lld  %s", now_s, hex_id(s.run_id).c_str(),
                 federation::role_name(s.role), federation::state_name(s.state), static_cast<long long>(s.step),
                 static_cast<long long>(s.steps), s.instance.c_str())
       << (message.empty() ? "" : "  " + message) << "\n"
       << std::flush;
}

}  // namespace gyrocosim::tap
