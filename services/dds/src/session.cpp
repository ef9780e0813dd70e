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

extern "C" void on_signal(int signal_number) { g_signal.store(signal_number); }

federation::ProtocolConfig protocol_config(const SessionConfig& c, const std::string& instance) {
  federation::ProtocolConfig p;
  p.role = static_cast<federation::Role>(c.role);
  p.instance = instance;
  p.protocol_version = kProtocolVersion;
  p.run_id = c.run_id;
  p.scenario_hash = c.scenario_hash;
  p.steps = c.steps;
  p.domain = c.domain;
  p.peer_timeout_s = c.peer_timeout;
  p.liveliness_timeout_s = c.liveliness_timeout;
  return p;
}

eprosima::fastrtps::Duration_t slice(std::chrono::milliseconds wait) {
  return eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(wait.count() * 1000000));
}

}  // namespace

std::string instance_name(const std::string& program) {
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  std::string instance = program + "@" + host + ":" + std::to_string(getpid());
  return instance.substr(0, 63);
}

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

// Runs in a Fast DDS thread: it only records what happened (and calls the arrival hook,
// which must not block); the main thread acts on it (no entity is created or deleted in
// a callback).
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
  void on_data_available(fdds::DataReader*) override {
    std::lock_guard<std::mutex> lock(hook_mutex_);
    if (arrival_hook_) arrival_hook_();
  }

  void set_arrival_hook(std::function<void()> hook) {
    std::lock_guard<std::mutex> lock(hook_mutex_);
    arrival_hook_ = std::move(hook);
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
  std::mutex hook_mutex_;
  std::function<void()> arrival_hook_;
};

Session::Session(const SessionConfig& config)
    : config_(config),
      instance_(instance_name(config.program)),
      protocol_(protocol_config(config, instance_)),
      listener_(std::make_unique<StatusListener>()),
      assert_period_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(config.liveliness_timeout / 4))) {
  participant_ = std::make_unique<Participant>(config.domain, instance_, run_partition(config.run_id),
                                               role_partition(role_name(config.role)));
  fdds::Topic* topic = participant_->topic(kStatusTopic, fdds::TypeSupport(new msg::StatusPubSubType()));

  fdds::DataWriterQos wqos = status_writer_qos(*participant_, config.liveliness_timeout);
  status_writer_ = check_created(participant_->publisher()->create_datawriter(topic, wqos, nullptr),
                                 std::string("the writer of topic '") + kStatusTopic + "'");
  fdds::DataReaderQos rqos = status_reader_qos(*participant_, config.liveliness_timeout);
  fdds::StatusMask mask = fdds::StatusMask::liveliness_changed() << fdds::StatusMask::subscription_matched()
                          << fdds::StatusMask::data_available();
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

void Session::set_status_arrival_hook(std::function<void()> hook) { listener_->set_arrival_hook(std::move(hook)); }

std::string Session::progress_note() const {
  const std::int64_t done = last_done();
  return done >= 0 ? " (this service completed every step up to " + std::to_string(done) + ")"
                   : std::string(" (this service completed no step)");
}

void Session::write_status(msg::State state, std::int64_t step, const std::string& message) {
  msg::Status status;
  status.protocol_version(kProtocolVersion);
  status.run_id(config_.run_id);
  status.scenario_hash(config_.scenario_hash);
  status.role(config_.role);
  status.state(state);
  status.step(step);
  status.steps(config_.steps);
  status.instance(instance_.substr(0, federation::kInstanceMax));
  status.message(message.substr(0, federation::kMessageMax));
  if (!status_writer_->write(&status)) {
    throw DdsError(std::string("announcing state '") + state_name(state) + "' on topic '" + kStatusTopic +
                   "' failed");
  }
  next_assert_ = Clock::now() + assert_period_;
}

void Session::announce(msg::State state, std::int64_t step, const std::string& message) {
  write_status(state, step, message);
  announced_ = state;
  announced_step_ = step;
  announced_message_ = message;
}

void Session::keep_alive_now(Clock::time_point now) {
  if (!announced_) {
    check(status_writer_->assert_liveliness(), "asserting the liveliness of this service");
    next_assert_ = now + assert_period_;
    return;
  }
  // Said again (a write asserts liveliness too); a member under way says how far it is.
  const bool under_way = protocol_.started() && (*announced_ == msg::STATE_READY || *announced_ == msg::STATE_RUNNING);
  if (under_way && config_.role != msg::ROLE_LOGGER) {
    announce(msg::STATE_RUNNING, last_done());
  } else {
    write_status(*announced_, announced_step_, announced_message_);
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
    announce(because_of_peer ? msg::STATE_STOPPED : msg::STATE_FAILED, last_done(), message);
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

void Session::act(const federation::Action& action) {
  switch (action.kind) {
    case federation::Action::none: return;
    case federation::Action::warn: std::cerr << config_.program << ": warning: " << action.text << "\n"; return;
    case federation::Action::refuse: throw Refused(action.text);
    case federation::Action::fail: throw DdsError(action.text);
    case federation::Action::stop: stop_because(action.text);
  }
}

bool Session::speaks_for_its_role(const msg::Status& status, const InstanceHandle& writer, bool& known) {
  known = true;
  // An unknown role is the protocol's to report (check_status).
  if (status.role() > msg::ROLE_LOGGER) return true;
  const std::optional<std::vector<std::string>> partitions = participant_->writer_partitions(writer);
  if (!partitions) {
    known = false;
    return false;
  }
  const std::string expected = role_partition(role_name(status.role()));
  for (const auto& p : *partitions) {
    if (p == expected) return true;
  }
  const federation::WriterId id = writer_id(writer);
  if (std::find(impostors_.begin(), impostors_.end(), id) == impostors_.end()) {
    impostors_.push_back(id);
    std::string list;
    for (const auto& p : *partitions) list += (list.empty() ? "'" : ", '") + federation::escaped(p) + "'";
    std::ostringstream guid;
    guid << eprosima::fastrtps::rtps::iHandle2GUID(writer);
    std::cerr << config_.program << ": warning: topic '" << kStatusTopic << "': ignoring the samples of writer "
              << guid.str() << ": it claims role " << role_name(status.role()) << " (instance '"
              << federation::escaped(status.instance().to_string()) << "') but is not in partition '" << expected
              << "', which only that role's identity may publish in (its partitions: "
              << (list.empty() ? std::string("none") : list) << "): another identity speaking for that role\n";
  }
  return false;
}

void Session::take_status() {
  msg::Status status;
  fdds::SampleInfo info;
  const federation::WriterId own = writer_id(status_writer_->get_instance_handle());
  const bool secure = participant_->secure();
  // Secure: those whose writer's discovery was not seen when they came, in order.
  std::vector<InstanceHandle> waiting;
  for (std::size_t n = unverified_.size(); n > 0; --n) {
    auto [sample, writer] = unverified_.front();
    unverified_.pop_front();
    bool known = true;
    const bool waits = std::find(waiting.begin(), waiting.end(), writer) != waiting.end();
    if (!waits && speaks_for_its_role(sample, writer, known)) {
      act(protocol_.on_status(from_msg(sample), writer_id(writer)));
    } else if (waits || !known) {
      waiting.push_back(writer);
      unverified_.emplace_back(sample, writer);
    }
  }
  for (;;) {
    ReturnCode rc = status_reader_->take_next_sample(&status, &info);
    if (rc == ReturnCode::RETCODE_NO_DATA) return;
    check(rc, std::string("taking a sample of topic '") + kStatusTopic + "'");
    if (!info.valid_data) continue;
    const federation::WriterId writer = writer_id(info.publication_handle);
    if (writer == own) continue;
    if (secure) {
      bool known = true;
      const bool waits = std::find(waiting.begin(), waiting.end(), info.publication_handle) != waiting.end();
      if (waits || !speaks_for_its_role(status, info.publication_handle, known)) {
        if (waits || !known) {
          waiting.push_back(info.publication_handle);
          unverified_.emplace_back(status, info.publication_handle);
        }
        continue;
      }
    }
    act(protocol_.on_status(from_msg(status), writer));
  }
}

void Session::check_lost() {
  if (!listener_->pending()) return;
  for (const auto& lost : listener_->drain()) act(protocol_.on_writer_lost(writer_id(lost.handle), lost.liveliness));
}

void Session::stop_because(const std::string& reason) {
  arm_exit_watchdog(kExitPeerFailed);
  // Said now, when it is detected: the way out (deliveries, the logger's last samples)
  // may take a moment more.
  std::cerr << config_.program << ": stopped: " << reason << progress_note();
  // Stopped in start-up: which of its own endpoints never matched tells which pair of
  // services did not discover (or, secured, authenticate) each other.
  if (!protocol_.started()) {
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

bool Session::others_settled() const { return protocol_.others_settled(); }

void Session::settle(std::chrono::milliseconds wait) noexcept {
  try {
    status_reader_->wait_for_unread_message(slice(wait));
    msg::Status status;
    fdds::SampleInfo info;
    while (status_reader_->take_next_sample(&status, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data) protocol_.note_after_failure(from_msg(status), writer_id(info.publication_handle));
    }
    if (listener_->pending()) {
      for (const auto& lost : listener_->drain()) protocol_.note_lost_after_failure(writer_id(lost.handle));
    }
  } catch (const std::exception& e) {
    std::cerr << config_.program << ": warning: reading the status topic after the failure: " << e.what() << "\n";
  }
}

void Session::poll() {
  keep_alive();
  if (int sig = pending_signal()) {
    arm_exit_watchdog(kExitSignalBase + sig);
    throw Interrupted(sig);
  }
  take_status();
  check_lost();
}

void Session::idle() {
  on_idle();
  status_reader_->wait_for_unread_message(slice(kWaitSlice));
  poll();
}

bool Session::from_member(msg::Role role, const InstanceHandle& publication) const {
  return protocol_.from_member(to_role(role), writer_id(publication));
}

std::size_t Session::status_writers_matched() const {
  fdds::SubscriptionMatchedStatus matched;
  check(status_reader_->get_subscription_matched_status(matched), "reading the match status of the status topic");
  return static_cast<std::size_t>(std::max(0, matched.current_count));
}

std::string Session::own_unmatched() const {
  std::string text;
  for (const Endpoint* e : endpoints_) {
    std::string missing = e->unmatched();
    if (!missing.empty()) text += (text.empty() ? "" : "; ") + missing;
  }
  return text;
}

void Session::start() {
  protocol_.begin_startup(Clock::now());
  announce(msg::STATE_STARTING, -1);
  for (;;) {
    poll();
    const federation::StartupStep next = protocol_.startup(Clock::now(), own_unmatched(), status_writers_matched());
    if (next.announce_ready) announce(msg::STATE_READY, -1);
    act(next.action);
    if (next.start) break;
    // Matching is not a sample: look again after a short sleep even when nothing arrives.
    status_reader_->wait_for_unread_message(slice(std::chrono::milliseconds(20)));
  }
  started_at_ = Clock::now();
}

void Session::wait_for_window(std::int64_t step) {
  poll();
  while (!window_open(step)) idle();
}

void Session::wait_acknowledged(fdds::DataWriter* writer, const std::string& what) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(config_.peer_timeout));
  for (;;) {
    ReturnCode rc = writer->wait_for_acknowledgments(slice(kWaitSlice));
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
  // leave before it had taken its DONE would take it for lost.
  wait_acknowledged(status_writer_, std::string("topic '") + kStatusTopic + "' (this service's DONE)");
  poll();
  while (!protocol_.finished()) idle();
}

void Session::announce_finished(std::int64_t last_step) {
  protocol_.mark_finished();
  announce(msg::STATE_FINISHED, last_step);
  ReturnCode rc = status_writer_->wait_for_acknowledgments(
      eprosima::fastrtps::Duration_t(static_cast<long double>(config_.peer_timeout)));
  if (rc != ReturnCode::RETCODE_OK) {
    std::cerr << config_.program << ": warning: not every peer acknowledged the end of the run within "
              << config_.peer_timeout << " s\n";
  }
}

}  // namespace gyrocosim::dds
