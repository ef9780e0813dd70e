#include "gyrocosim/dds/session.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <iostream>
#include <sstream>
#include <thread>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "gyrocosim/dds/error.hpp"
#include "gyrocosim/dds/exit.hpp"
#include "gyrocosim/dds/qos.hpp"
#include "gyrocosim/dds/test_hooks.hpp"

namespace gyrocosim::dds {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using InstanceHandle = eprosima::fastrtps::rtps::InstanceHandle_t;

namespace {

std::atomic<int> g_signal{0};

constexpr msg::Role kRoles[] = {msg::ROLE_TRAJECTORY, msg::ROLE_PLANT, msg::ROLE_CORRECTION, msg::ROLE_LOGGER};

extern "C" void on_signal(int signal_number) { g_signal.store(signal_number); }

std::string make_instance(const std::string& program) {
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  std::string instance = program + "@" + host + ":" + std::to_string(getpid());
  return instance.substr(0, 63);
}

std::string hex(std::uint64_t value) {
  std::ostringstream out;
  out << "0x" << std::hex << value;
  return out.str();
}

}  // namespace

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int pending_signal() { return g_signal.load(); }

std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

// Runs in a Fast DDS thread: it only records what happened, the main thread acts on it
// (no entity is created or deleted in a callback).
class Session::StatusListener : public fdds::DataReaderListener {
 public:
  struct Lost {
    InstanceHandle handle;
    bool liveliness;  // true: lease expired; false: the writer left the domain
  };

  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) override {
    if (status.not_alive_count_change > 0) push({status.last_publication_handle, true});
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    if (status.current_count_change < 0) push({status.last_publication_handle, false});
  }

  bool pending() const { return pending_.load(); }
  std::vector<Lost> drain() {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.store(false);
    return std::move(lost_);
  }

 private:
  void push(const Lost& lost) {
    std::lock_guard<std::mutex> lock(mutex_);
    lost_.push_back(lost);
    pending_.store(true);
  }
  std::mutex mutex_;
  std::vector<Lost> lost_;
  std::atomic<bool> pending_{false};
};

Session::Session(const SessionConfig& config)
    : config_(config),
      instance_(make_instance(config.program)),
      listener_(std::make_unique<StatusListener>()),
      assert_period_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(config.liveliness_timeout / 4))) {
  participant_ = std::make_unique<Participant>(config.domain, instance_);
  fdds::Topic* topic = participant_->topic(kStatusTopic, fdds::TypeSupport(new msg::StatusPubSubType()));

  fdds::DataWriterQos wqos = status_writer_qos(*participant_, config.liveliness_timeout);
  status_writer_ = check_created(participant_->publisher()->create_datawriter(topic, wqos, nullptr),
                                 std::string("the writer of topic '") + kStatusTopic + "'");
  fdds::DataReaderQos rqos = status_reader_qos(*participant_, config.liveliness_timeout);
  fdds::StatusMask mask = fdds::StatusMask::liveliness_changed() << fdds::StatusMask::subscription_matched();
  status_reader_ = participant_->subscriber()->create_datareader(topic, rqos, listener_.get(), mask);
  if (status_reader_ == nullptr) {
    participant_->publisher()->delete_datawriter(status_writer_);
    throw DdsError(std::string("could not create the reader of topic '") + kStatusTopic + "'");
  }
}

Session::~Session() {
  if (!endpoints_.empty()) std::cerr << "warning: session deleted before its endpoints\n";
  auto report = [](const ReturnCode& rc, const char* what) {
    if (rc != ReturnCode::RETCODE_OK) std::cerr << "warning: " << what << ": " << return_code_name(rc) << "\n";
  };
  report(status_reader_->set_listener(nullptr), "removing the status listener");
  report(participant_->subscriber()->delete_datareader(status_reader_), "deleting the status reader");
  report(participant_->publisher()->delete_datawriter(status_writer_), "deleting the status writer");
}

void Session::add(Endpoint* endpoint) { endpoints_.push_back(endpoint); }

void Session::remove(Endpoint* endpoint) {
  endpoints_.erase(std::remove(endpoints_.begin(), endpoints_.end(), endpoint), endpoints_.end());
}

void Session::announce(msg::State state, std::int64_t step, const std::string& message) {
  msg::Status status;
  status.protocol_version(kProtocolVersion);
  status.run_id(config_.run_id);
  status.scenario_hash(config_.scenario_hash);
  status.role(config_.role);
  status.state(state);
  status.step(step);
  status.steps(config_.steps);
  status.instance(instance_.substr(0, 63));
  status.message(message.substr(0, 255));
  if (!status_writer_->write(&status)) {
    throw DdsError(std::string("announcing state '") + state_name(state) + "' on topic '" + kStatusTopic +
                   "' failed");
  }
}

void Session::deliver_before_teardown(fdds::DataWriter* writer) noexcept {
  const auto now = Clock::now();
  if (delivery_deadline_ == Clock::time_point{}) delivery_deadline_ = now + std::chrono::seconds(1);
  const double left = std::chrono::duration<double>(delivery_deadline_ - now).count();
  if (left > 0.0) writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<long double>(left)));
}

void Session::announce_failure(const std::string& message, bool because_of_peer) noexcept {
  try {
    announce(because_of_peer ? msg::STATE_STOPPED : msg::STATE_FAILED, last_done_, message);
    hang_if_asked();
    // Give the peers a moment to receive the reason before this participant goes away.
    ReturnCode rc = status_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
    // A lost peer cannot acknowledge: only an own failure should reach every peer.
    if (rc != ReturnCode::RETCODE_OK && !because_of_peer) {
      std::cerr << config_.program << ": warning: not every peer acknowledged the failure report within 1 s\n";
    }
  } catch (const std::exception& e) {
    std::cerr << config_.program << ": warning: could not announce the failure: " << e.what() << "\n";
  }
}

void Session::take_status() {
  msg::Status status;
  fdds::SampleInfo info;
  for (;;) {
    ReturnCode rc = status_reader_->take_next_sample(&status, &info);
    if (rc == ReturnCode::RETCODE_NO_DATA) return;
    check(rc, std::string("taking a sample of topic '") + kStatusTopic + "'");
    if (!info.valid_data) continue;
    const std::string instance = status.instance().to_string();
    if (instance == instance_) continue;
    if (std::find(ignored_.begin(), ignored_.end(), instance) != ignored_.end()) continue;
    const std::string who = std::string(role_name(status.role())) + " (" + instance + ")";
    if (status.protocol_version() != kProtocolVersion) {
      throw std::runtime_error("service " + who + " speaks protocol version " +
                               std::to_string(status.protocol_version()) + ", this one version " +
                               std::to_string(kProtocolVersion) + ": rebuild all services from one source");
    }
    if (status.run_id() != config_.run_id) {
      // Another co-simulation on this domain. Its endpoints match this run's (same topics),
      // so it could not be ignored safely: a reader that never takes would in the end
      // block this run's reliable writers. Runs are isolated by domain: fail safe.
      throw std::runtime_error("refused service " + who + ": it belongs to run " + hex(status.run_id()) +
                               ", this service to run " + hex(config_.run_id) + " on domain " +
                               std::to_string(config_.domain) +
                               " (start all four with the same --run-id; give each run its own --domain)");
    }
    if (status.scenario_hash() != config_.scenario_hash) {
      throw std::runtime_error("refused service " + who + ": it read a different scenario (hash " +
                               hex(status.scenario_hash()) + ", this one " + hex(config_.scenario_hash) +
                               "): all four services must read the same scenario file");
    }
    auto same = [&](const Peer& p) { return p.instance == instance; };
    auto it = std::find_if(peers_.begin(), peers_.end(), same);
    if (it == peers_.end()) {
      const Peer* other = find_peer(status.role());
      if (status.role() == config_.role || other != nullptr) {
        const std::string holder = status.role() == config_.role ? instance_ : other->instance;
        if (started_) {
          // A second instance joining a running co-simulation: it refuses itself (it sees
          // that its role is taken); the run goes on without it.
          std::cerr << config_.program << ": warning: ignoring service " << who << ": " << holder
                    << " already has that role in run " << hex(config_.run_id) << "\n";
          ignored_.push_back(instance);
          continue;
        }
        if (status.role() == config_.role) {
          throw std::runtime_error("another " + std::string(role_name(config_.role)) + " service (" + instance +
                                   ") already takes part in run " + hex(config_.run_id) + " on domain " +
                                   std::to_string(config_.domain) + ": this one (" + instance_ +
                                   ") refuses to join (one instance of each service per run and domain)");
        }
        throw std::runtime_error("refused service " + who + ": " + holder + " already has that role in run " +
                                 hex(config_.run_id) + " (one instance of each service per run and domain)");
      }
      peers_.push_back(Peer{instance, status.role(), status.state(), status.step(), info.publication_handle});
      it = std::prev(peers_.end());
    }
    it->state = status.state();
    it->step = status.step();
    it->handle = info.publication_handle;
    if (status.state() == msg::STATE_STOPPED) stop_because(status.message().to_string());
    if (status.state() == msg::STATE_FAILED) {
      const std::string when =
          status.step() < 0 ? "before completing any step" : "after step " + std::to_string(status.step());
      stop_because("service " + who + " failed " + when + ": " + status.message().to_string());
    }
    if (status.role() == msg::ROLE_LOGGER) {
      if (status.state() == msg::STATE_RUNNING || status.state() == msg::STATE_FINISHED) {
        logger_step_ = std::max(logger_step_, status.step());
      }
      if (status.state() == msg::STATE_FINISHED) finished_ = true;
    }
  }
}

void Session::check_lost() {
  if (!listener_->pending()) return;
  for (const auto& lost : listener_->drain()) {
    if (finished_) continue;
    auto it = std::find_if(peers_.begin(), peers_.end(), [&](const Peer& p) { return p.handle == lost.handle; });
    if (it == peers_.end()) continue;  // never took part (or this service itself)
    // A service that announced DONE had every sample acknowledged and leaves only once it
    // has the logger's FINISHED, which may still be on its way here (a lossy network).
    if (it->state == msg::STATE_DONE && !lost.liveliness) {
      it->lost = true;
      continue;
    }
    std::ostringstream text;
    text << "lost service " << role_name(it->role) << " (" << it->instance << "): ";
    if (lost.liveliness) {
      text << "no sign of life for " << config_.liveliness_timeout
           << " s (cosim.liveliness_timeout): killed or hung?";
    } else {
      text << "it left the domain before the end of the run";
    }
    const std::int64_t received = last_step_from_[it->role];
    if (received >= 0) text << "; last step received from it: " << received;
    // The last step of the run known to be complete: all its samples recorded.
    const std::int64_t recorded = config_.role == msg::ROLE_LOGGER ? last_done_ : logger_step_;
    if (recorded >= 0) text << "; the logger has recorded every step up to " << recorded;
    it->lost = true;
    stop_because(text.str());
  }
}

void Session::stop_because(const std::string& reason) {
  arm_exit_watchdog(kExitPeerFailed);
  // Said now, when it is detected: the way out (deliveries, the logger's last samples)
  // may take a moment more.
  std::cerr << config_.program << ": stopped: " << reason
            << (last_done_ >= 0 ? " (this service completed every step up to " + std::to_string(last_done_) + ")"
                                : std::string(" (this service completed no step)"));
  // Stopped in start-up: which of its own endpoints never matched tells which pair of
  // services did not discover (or, secured, authenticate) each other.
  if (!started_) {
    std::string own;
    try {
      own = own_unmatched();
    } catch (const std::exception& e) {
      own = e.what();  // a second writer on a topic: the reason given stays the first failure
    }
    if (!own.empty()) std::cerr << "; at that moment this service still waited for: " << own;
  }
  std::cerr << "\n";
  throw PeerError(reason);
}

bool Session::others_settled() const {
  for (msg::Role role : kRoles) {
    if (role == config_.role) continue;
    const Peer* p = find_peer(role);
    const bool gone = p == nullptr || p->lost || p->state == msg::STATE_FAILED || p->state == msg::STATE_STOPPED ||
                      p->state == msg::STATE_DONE || p->state == msg::STATE_FINISHED;
    if (!gone) return false;
  }
  return true;
}

void Session::settle(std::chrono::milliseconds wait) noexcept {
  try {
    status_reader_->wait_for_unread_message(
        eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(wait.count() * 1000000)));
    msg::Status status;
    fdds::SampleInfo info;
    while (status_reader_->take_next_sample(&status, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::string instance = status.instance().to_string();
      for (Peer& p : peers_) {
        if (p.instance == instance) p.state = status.state();
      }
    }
    if (listener_->pending()) {
      for (const auto& lost : listener_->drain()) {
        for (Peer& p : peers_) {
          if (p.handle == lost.handle) p.lost = true;
        }
      }
    }
  } catch (const std::exception& e) {
    std::cerr << config_.program << ": warning: reading the status topic after the failure: " << e.what() << "\n";
  }
}

void Session::keep_alive_now(Clock::time_point now) {
  check(status_writer_->assert_liveliness(), "asserting the liveliness of this service");
  next_assert_ = now + assert_period_;
}

void Session::poll() {
  keep_alive();
  if (int sig = pending_signal()) {
    arm_exit_watchdog(128 + sig);
    throw Interrupted(sig);
  }
  take_status();
  check_lost();
}

void Session::idle() {
  on_idle();
  status_reader_->wait_for_unread_message(
      eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(kWaitSlice.count() * 1000000)));
  poll();
}

bool Session::from_member(msg::Role role, const InstanceHandle& publication) const {
  const Peer* peer = find_peer(role);
  if (peer == nullptr) return false;
  return eprosima::fastrtps::rtps::iHandle2GUID(peer->handle).guidPrefix ==
         eprosima::fastrtps::rtps::iHandle2GUID(publication).guidPrefix;
}

const Session::Peer* Session::find_peer(msg::Role role) const {
  for (const Peer& p : peers_) {
    if (p.role == role) return &p;
  }
  return nullptr;
}

bool Session::all_ready() const {
  for (msg::Role role : kRoles) {
    if (role == config_.role) continue;
    const Peer* peer = find_peer(role);
    if (peer == nullptr || peer->state == msg::STATE_STARTING) return false;
  }
  // Not before the state of every status writer on the domain is known (each keeps its
  // last sample, TRANSIENT_LOCAL, but samples of different writers arrive in any order):
  // a service that joins a running run must see the instance that already has its role
  // before it could take the others' READY for an invitation. The count includes this
  // service's own writer.
  fdds::SubscriptionMatchedStatus matched;
  check(status_reader_->get_subscription_matched_status(matched), "reading the match status of the status topic");
  const std::size_t known = 1 + peers_.size() + ignored_.size();
  return known >= static_cast<std::size_t>(matched.current_count);
}

std::string Session::own_unmatched() const {
  std::string text;
  for (const Endpoint* e : endpoints_) {
    std::string missing = e->unmatched();
    if (!missing.empty()) text += (text.empty() ? "" : "; ") + missing;
  }
  return text;
}

std::string Session::startup_report(double waited_s) const {
  std::ostringstream text;
  text << "start-up failed after " << waited_s << " s (cosim.peer_timeout or --peer-timeout): ";
  std::string missing, unready;
  for (msg::Role role : kRoles) {
    if (role == config_.role) continue;
    const Peer* peer = find_peer(role);
    if (peer == nullptr) {
      missing += (missing.empty() ? "" : ", ") + std::string(role_name(role));
    } else if (peer->state == msg::STATE_STARTING) {
      unready += (unready.empty() ? "" : ", ") + std::string(role_name(role)) + " (" + peer->instance + ")";
    }
  }
  if (!missing.empty()) {
    // The others wait for the missing ones too: naming them is the whole story.
    text << "missing service(s): " << missing << " (never seen on domain " << config_.domain << " in run "
         << hex(config_.run_id) << ")";
    return text.str();
  }
  if (!unready.empty()) text << "service(s) seen but not ready (endpoints not matched): " << unready;
  std::string own = own_unmatched();
  if (!own.empty()) text << (unready.empty() ? "" : "; ") << "this service still waits for: " << own;
  return text.str();
}

void Session::start() {
  const auto begin = Clock::now();
  const auto deadline = begin + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(config_.peer_timeout));
  announce(msg::STATE_STARTING, -1);
  bool ready = false;
  for (;;) {
    poll();
    if (!ready && own_unmatched().empty()) {
      announce(msg::STATE_READY, -1);
      ready = true;
    }
    if (ready && all_ready()) {
      refuse_if_under_way();
      break;
    }
    if (Clock::now() >= deadline) {
      throw DdsError(startup_report(std::chrono::duration<double>(Clock::now() - begin).count()));
    }
    // Matching is not a sample: look again after a short sleep even when nothing arrives.
    status_reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 20000000));
  }
  started_at_ = Clock::now();
  started_ = true;
}

// A service cannot be late for its own run: the logger cannot report a recorded step
// (RUNNING or FINISHED with a step >= 0) before every member published step 0. So a
// service that sees one at start-up is a second instance joining a run under way. (Not
// DONE: the trajectory may finish a short run before a slow member has started.)
void Session::refuse_if_under_way() const {
  for (const Peer& p : peers_) {
    const bool recorded = p.state == msg::STATE_RUNNING || p.state == msg::STATE_FINISHED;
    if (p.role == msg::ROLE_LOGGER && recorded && p.step >= 0) {
      throw std::runtime_error("run " + hex(config_.run_id) + " on domain " + std::to_string(config_.domain) +
                               " is already under way (" + role_name(p.role) + " (" + p.instance + ") is " +
                               state_name(p.state) + " at step " + std::to_string(p.step) + "): this " +
                               role_name(config_.role) + " service (" + instance_ +
                               ") refuses to join (one instance of each service per run and domain)");
    }
  }
}

void Session::wait_for_logger(std::int64_t step) {
  poll();
  while (logger_step_ < step) idle();
}

void Session::wait_acknowledged(fdds::DataWriter* writer, const std::string& what) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(config_.peer_timeout));
  for (;;) {
    ReturnCode rc = writer->wait_for_acknowledgments(
        eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(kWaitSlice.count() * 1000000)));
    if (rc == ReturnCode::RETCODE_OK) return;
    // Fast DDS 2.9 reports a timeout of wait_for_acknowledgments() as RETCODE_ERROR.
    if (rc != ReturnCode::RETCODE_TIMEOUT && rc != ReturnCode::RETCODE_ERROR) {
      check(rc, "waiting for the acknowledgements of " + what);
    }
    poll();
    if (Clock::now() >= deadline) {
      throw DdsError("the readers of " + what + " did not acknowledge its last samples within " +
                     std::to_string(config_.peer_timeout) + " s");
    }
  }
}

void Session::finish(std::int64_t last_step) {
  for (Endpoint* e : endpoints_) e->wait_acknowledged();
  announce(msg::STATE_DONE, last_step);
  // Every peer holds this DONE before this service may leave: the logger's FINISHED can
  // come first (it needs only the plant's last record), and a peer that saw this one
  // leave before it had taken its DONE took it for lost (bench.quick under ctest -j4: the
  // correction computer, at its own end of run, named the finished plant lost).
  wait_acknowledged(status_writer_, std::string("topic '") + kStatusTopic + "' (this service's DONE)");
  poll();
  while (!finished_) idle();
}

void Session::announce_finished(std::int64_t last_step) {
  finished_ = true;
  announce(msg::STATE_FINISHED, last_step);
  ReturnCode rc = status_writer_->wait_for_acknowledgments(
      eprosima::fastrtps::Duration_t(static_cast<long double>(config_.peer_timeout)));
  if (rc != ReturnCode::RETCODE_OK) {
    std::cerr << config_.program << ": warning: not every peer acknowledged the end of the run within "
              << config_.peer_timeout << " s\n";
  }
}

}  // namespace gyrocosim::dds
