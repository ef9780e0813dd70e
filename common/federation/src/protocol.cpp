#include "gyrocosim/federation/protocol.hpp"

#include <algorithm>
#include <sstream>

namespace gyrocosim::federation {

namespace {

bool contains(const std::vector<WriterId>& list, const WriterId& writer) {
  return std::find(list.begin(), list.end(), writer) != list.end();
}

// "plant (gyro-plant@host:42)", or the raw role number of a sample not yet checked.
std::string who(const WireStatus& s) {
  const bool known = s.role >= 0 && s.role < static_cast<std::int64_t>(kLoopRoles.size());
  const std::string role = known ? role_name(static_cast<Role>(s.role)) : "role " + std::to_string(s.role);
  return role + " (" + escaped(s.instance) + ")";
}

bool gone(State s) {
  return s == State::failed || s == State::stopped || s == State::done || s == State::finished;
}

}  // namespace

Protocol::Protocol(ProtocolConfig config) : config_(std::move(config)) {}

std::string Protocol::hex(std::uint64_t value) const {
  std::ostringstream out;
  out << "0x" << std::hex << value;
  return out.str();
}

const Protocol::Peer* Protocol::find(Role role) const {
  for (const Peer& p : peers_) {
    if (p.role == role) return &p;
  }
  return nullptr;
}

Protocol::Peer* Protocol::find_writer(const WriterId& writer) {
  for (Peer& p : peers_) {
    if (p.writer == writer) return &p;
  }
  return nullptr;
}

Action Protocol::on_status(const WireStatus& sample, const WriterId& writer) {
  if (contains(ignored_, writer)) return {};
  if (!contains(writers_, writer)) writers_.push_back(writer);
  const std::string sender = who(sample);
  if (sample.protocol_version != config_.protocol_version) {
    return {Action::refuse, "service " + sender + " speaks protocol version " +
                                std::to_string(sample.protocol_version) + ", this one version " +
                                std::to_string(config_.protocol_version) + ": rebuild all services from one source"};
  }
  if (sample.run_id != config_.run_id) {
    // Only a misconfigured or forged participant can be in this run's partition with
    // another run id; its endpoints match this run's: fail safe.
    return {Action::refuse, "refused service " + sender + ": it belongs to run " + hex(sample.run_id) +
                                ", this service to run " + hex(config_.run_id) +
                                " (a status sample of another run in this run's partition on domain " +
                                std::to_string(config_.domain) + ")"};
  }
  if (sample.scenario_hash != config_.scenario_hash) {
    return {Action::refuse, "refused service " + sender + ": it read a different scenario (hash " +
                                hex(sample.scenario_hash) + ", this one " + hex(config_.scenario_hash) +
                                "): all four services must read the same scenario file"};
  }
  const Checked checked = check_status(sample, config_.steps);
  if (!checked.status) {
    if (contains(warned_, writer)) return {};
    warned_.push_back(writer);
    return {Action::warn, "topic 'gyrocosim/status': ignoring a sample of " + sender + ": " + checked.error};
  }
  const Status& s = *checked.status;
  Peer* peer = nullptr;
  for (Peer& p : peers_) {
    if (p.instance == s.instance) peer = &p;
  }
  if (peer == nullptr) {
    const Peer* holder = find(s.role);
    if (s.role == config_.role || holder != nullptr) {
      const std::string held_by = s.role == config_.role ? config_.instance : holder->instance;
      const std::string run = hex(config_.run_id);
      if (started_) {
        ignored_.push_back(writer);
        return {Action::warn, "ignoring service " + sender + ": " + held_by + " already has that role in run " + run};
      }
      if (s.role == config_.role) {
        return {Action::refuse, "another " + std::string(role_name(config_.role)) + " service (" + s.instance +
                                    ") already takes part in run " + run + " on domain " +
                                    std::to_string(config_.domain) + ": this one (" + config_.instance +
                                    ") refuses to join (one instance of each service per run and domain)"};
      }
      return {Action::refuse, "refused service " + sender + ": " + held_by + " already has that role in run " + run +
                                  " (one instance of each service per run and domain)"};
    }
    peers_.push_back(Peer{s.instance, s.role, s.state, s.step, writer});
    peer = &peers_.back();
  }
  peer->state = s.state;
  peer->step = s.step;
  peer->writer = writer;
  if (s.role == Role::logger && (s.state == State::running || s.state == State::finished)) {
    logger_step_ = std::max(logger_step_, s.step);
  }
  if (s.role == Role::logger && s.state == State::finished) finished_ = true;
  if (s.state == State::stopped) return {Action::stop, escaped(s.message)};
  if (s.state == State::failed) {
    const std::string when = s.step < 0 ? "before completing any step" : "after step " + std::to_string(s.step);
    return {Action::stop, "service " + sender + " failed " + when + ": " + escaped(s.message)};
  }
  return {};
}

Action Protocol::on_writer_lost(const WriterId& writer, bool liveliness) {
  if (finished_) return {};
  Peer* peer = find_writer(writer);
  if (peer == nullptr || peer->lost) return {};  // never took part
  peer->lost = true;
  // A member that announced DONE had every sample acknowledged and leaves only once it
  // has the logger's FINISHED, which may still be on its way here (a lossy network).
  if (peer->state == State::done && !liveliness) return {};
  std::ostringstream text;
  text << "lost service " << role_name(peer->role) << " (" << peer->instance << "): ";
  if (liveliness) {
    text << "no sign of life for " << config_.liveliness_timeout_s << " s (cosim.liveliness_timeout): killed or hung?";
  } else {
    text << "it left the domain before the end of the run";
  }
  const std::int64_t received = last_step_from_[static_cast<int>(peer->role)];
  if (received >= 0) text << "; last step received from it: " << received;
  // The last step of the run known to be complete: all its samples recorded.
  const std::int64_t recorded = config_.role == Role::logger ? last_done_ : logger_step_;
  if (recorded >= 0) text << "; the logger has recorded every step up to " << recorded;
  return {Action::stop, text.str()};
}

void Protocol::begin_startup(Clock::time_point now) { begin_ = now; }

bool Protocol::all_ready(std::size_t status_writers) const {
  for (Role role : kLoopRoles) {
    if (role == config_.role) continue;
    const Peer* p = find(role);
    if (p == nullptr || p->state == State::starting) return false;
  }
  // Not before the state of every status writer matched is known (each keeps its last
  // sample, TRANSIENT_LOCAL, but samples of different writers arrive in any order). The
  // count includes this service's own writer.
  return 1 + writers_.size() >= status_writers;
}

Action Protocol::refuse_if_under_way() const {
  // The logger cannot report a recorded step before every member published step 0: a
  // service that sees one at start-up is a second instance joining a run under way.
  // (Not DONE: the trajectory may finish a short run before a slow member has started.)
  for (const Peer& p : peers_) {
    const bool recorded = p.state == State::running || p.state == State::finished;
    if (p.role == Role::logger && recorded && p.step >= 0) {
      return {Action::refuse, "run " + hex(config_.run_id) + " on domain " + std::to_string(config_.domain) +
                                  " is already under way (" + role_name(p.role) + " (" + p.instance + ") is " +
                                  state_name(p.state) + " at step " + std::to_string(p.step) + "): this " +
                                  role_name(config_.role) + " service (" + config_.instance +
                                  ") refuses to join (one instance of each service per run and domain)"};
    }
  }
  return {};
}

std::string Protocol::startup_report(double waited_s, const std::string& own_unmatched) const {
  std::ostringstream text;
  text << "start-up failed after " << waited_s << " s (cosim.peer_timeout or --peer-timeout): ";
  std::string missing, unready;
  for (Role role : kLoopRoles) {
    if (role == config_.role) continue;
    const Peer* p = find(role);
    if (p == nullptr) {
      missing += (missing.empty() ? "" : ", ") + std::string(role_name(role));
    } else if (p->state == State::starting) {
      unready += (unready.empty() ? "" : ", ") + std::string(role_name(role)) + " (" + p->instance + ")";
    }
  }
  if (!missing.empty()) {
    // The others wait for the missing ones too: naming them is the whole story.
    text << "missing service(s): " << missing << " (never seen on domain " << config_.domain << " in run "
         << hex(config_.run_id) << ")";
    return text.str();
  }
  if (!unready.empty()) text << "service(s) seen but not ready (endpoints not matched): " << unready;
  if (!own_unmatched.empty()) text << (unready.empty() ? "" : "; ") << "this service still waits for: " << own_unmatched;
  return text.str();
}

StartupStep Protocol::startup(Clock::time_point now, const std::string& own_unmatched, std::size_t status_writers) {
  StartupStep next;
  if (started_) return next;
  if (!ready_announced_ && own_unmatched.empty()) {
    ready_announced_ = true;
    next.announce_ready = true;
  }
  if (ready_announced_ && all_ready(status_writers)) {
    next.action = refuse_if_under_way();
    if (next.action.kind == Action::none) {
      started_ = true;
      next.start = true;
    }
    return next;
  }
  const double waited = std::chrono::duration<double>(now - begin_).count();
  if (waited >= config_.peer_timeout_s) next.action = {Action::fail, startup_report(waited, own_unmatched)};
  return next;
}

bool Protocol::window_open(std::int64_t step) const {
  switch (config_.role) {
    case Role::trajectory: return logger_step_ >= step - kTrajectoryLead;
    case Role::plant: return logger_step_ >= step - kPlantLead;
    case Role::correction:
    case Role::logger: return true;
  }
  return true;
}

bool Protocol::others_settled() const {
  for (Role role : kLoopRoles) {
    if (role == config_.role) continue;
    const Peer* p = find(role);
    if (!(p == nullptr || p->lost || gone(p->state))) return false;
  }
  return true;
}

void Protocol::note_after_failure(const WireStatus& sample, const WriterId& writer) {
  const Checked checked = check_status(sample, config_.steps);
  if (!checked.status || sample.run_id != config_.run_id) return;
  for (Peer& p : peers_) {
    if (p.instance == checked.status->instance && p.writer == writer) p.state = checked.status->state;
  }
}

void Protocol::note_lost_after_failure(const WriterId& writer) {
  if (Peer* p = find_writer(writer)) p->lost = true;
}

bool Protocol::from_member(Role role, const WriterId& writer) const {
  const Peer* p = find(role);
  return p != nullptr && p->writer.same_participant(writer);
}

}  // namespace gyrocosim::federation
