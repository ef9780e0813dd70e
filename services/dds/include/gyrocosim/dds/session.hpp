#pragma once
// The co-simulation protocol around the data topics, on the status topic
// ("gyrocosim/status": reliable, TRANSIENT_LOCAL, one sample per service kept):
//
// start-up  every service creates all its endpoints, announces STARTING, and announces
//           READY once each of its writers has matched the readers it expects and each
//           of its readers has matched its one writer. It starts when all four roles are
//           READY with the same protocol version, run id and scenario hash (and it has
//           the last sample of every status writer it matched), or fails after
//           cosim.peer_timeout naming the services it did not see.
// each step see services/*/main.cpp: every sample carries run id and step, and a service
//           takes step k of a topic only after step k-1 (a gap, a repeat, another run or
//           a non-finite value is an error naming topic, step and field). The logger
//           announces RUNNING with its last written step every kProgressInterval steps;
//           the plant stays at most kPlantLead steps and the trajectory at most
//           kTrajectoryLead steps ahead of it, so no history can grow without bound.
// end       every writing service waits until its last samples are acknowledged,
//           announces DONE and waits for the logger's FINISHED (files closed, summary
//           written); then everyone exits 0.
// faults    a service that fails announces FAILED with the reason; a peer whose status
//           writer loses liveliness (MANUAL_BY_TOPIC, asserted by the main thread's
//           waits, takes and writes; lease cosim.liveliness_timeout) or leaves before FINISHED
//           is lost. Either stops every other service (PeerError), which announces
//           STOPPED passing the first failure on unchanged. A service that fails
//           itself gives what it wrote up to 1 s to be acknowledged (so the logger
//           records it: deliver_before_teardown).
// intruders a second instance of a role refuses to join a run that has one, or a run
//           under way (the logger has recorded a step: impossible before a member's
//           step 0); the run ignores it and goes on. Should one
//           get past start-up all the same (discovery showed it the others before the
//           instance that has its role), the readers take samples only from the
//           participants of the run's members (from_member), so nothing of it is mixed
//           in. A service of another run id on the domain stops the run with an error
//           naming both runs (fail safe: its endpoints match this run's, and a reader
//           that never takes would in the end block this run's reliable writers; runs
//           are isolated by domain). Every sample's run id is checked too.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "gyrocosim/dds/participant.hpp"
#include "gyrocosim/dds/topics.hpp"

namespace gyrocosim::dds {

inline constexpr std::uint32_t kProtocolVersion = 3;
inline constexpr const char* kStatusTopic = "gyrocosim/status";
inline constexpr std::int64_t kProgressInterval = 32;
inline constexpr std::int64_t kPlantLead = 256;
inline constexpr std::int64_t kTrajectoryLead = 512;
// Samples every data history must be able to hold (the largest lead plus one report).
inline constexpr std::int32_t kMinHistoryDepth = static_cast<std::int32_t>(kTrajectoryLead + 2 * kProgressInterval);
// How long a wait sleeps before it looks again at faults and signals.
inline constexpr std::chrono::milliseconds kWaitSlice{50};

struct SessionConfig {
  msg::Role role = msg::ROLE_TRAJECTORY;
  std::string program;  // gyro-plant, ...
  int domain = 0;
  std::uint64_t run_id = 0;
  std::uint64_t scenario_hash = 0;
  std::int64_t steps = 0;  // the last step N
  std::int64_t dt_ns = 0;
  double peer_timeout = 30.0;        // [s]
  double liveliness_timeout = 5.0;   // [s]
};

class Session;

// A data writer or reader that start-up waits for and end of run drains.
class Endpoint {
 public:
  virtual ~Endpoint() = default;
  // Empty when matched as expected; else what is missing. Throws on a duplicate writer.
  virtual std::string unmatched() const = 0;
  // Writers: block until every matched reader acknowledged every sample.
  virtual void wait_acknowledged() {}
};

// The signal (SIGINT/SIGTERM) received, 0 if none; set by the handler of install_signal_handlers().
void install_signal_handlers();
int pending_signal();

std::uint64_t fnv1a64(const std::string& text);

class Session {
 public:
  explicit Session(const SessionConfig& config);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  Participant& participant() { return *participant_; }
  const SessionConfig& config() const { return config_; }
  const std::string& instance() const { return instance_; }

  void add(Endpoint* endpoint);
  void remove(Endpoint* endpoint);

  // The start-up handshake. Throws DdsError (timeout, naming the missing services),
  // PeerError (a peer failed) or Interrupted.
  void start();
  std::chrono::steady_clock::time_point started_at() const { return started_at_; }

  // Reads the status topic; throws PeerError if a peer failed or was lost, Interrupted
  // on a signal, std::runtime_error on another run, protocol version or scenario.
  void poll();
  // Sleeps at most one slice on the status topic, then poll().
  void idle();
  // Called whenever this service is about to wait for a sample or a peer (the logger
  // flushes its files then: an idle logger has everything it received on disk).
  void set_idle_hook(std::function<void()> hook) { idle_hook_ = std::move(hook); }
  void on_idle() {
    if (idle_hook_) idle_hook_();
  }
  // Asserts this service's liveliness if a quarter of the lease has passed: called by
  // poll() and by every take and write, so that a service loses it only when its main
  // thread stops (killed, stopped or hung), never while it works.
  void keep_alive() {
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_assert_) keep_alive_now(now);
  }

  // Flow control: blocks until the logger has written every topic up to `step`.
  void wait_for_logger(std::int64_t step);
  std::int64_t logger_step() const { return logger_step_; }
  // Whether a data sample's writer belongs to the participant of the service that has
  // `role` in this run: a second instance that got past start-up all the same (a race of
  // discovery) has its samples discarded, never mixed in.
  bool from_member(msg::Role role, const eprosima::fastrtps::rtps::InstanceHandle_t& publication) const;
  // Data readers record what they received, to name the last step of a lost peer.
  void note_received(msg::Role from, std::int64_t step) { last_step_from_[from] = step; }
  // The last step this service completed, reported with a failure.
  void step_done(std::int64_t step) { last_done_ = step; }
  std::int64_t last_done() const { return last_done_; }

  void announce(msg::State state, std::int64_t step, const std::string& message = {});
  // A data writer deleted while an exception unwinds (this service stops): what it wrote
  // is valid and gets up to 1 s in all to be acknowledged, so that the logger records it
  // (a deleted writer drops what was not acknowledged; a lost reader never acknowledges).
  void deliver_before_teardown(eprosima::fastdds::dds::DataWriter* writer) noexcept;
  // After a failure (the logger, to record what is still coming): reads the status topic
  // for at most `wait` without throwing, and whether every other service is gone or
  // has announced why it stopped (so it has delivered what it wrote).
  void settle(std::chrono::milliseconds wait) noexcept;
  bool others_settled() const;
  // Best effort (never throws): FAILED (or, when `because_of_peer`, STOPPED) with the
  // reason and last_done(), given a moment to be delivered.
  void announce_failure(const std::string& message, bool because_of_peer) noexcept;

  // End of run for a service that writes data: acknowledgements, DONE, wait for FINISHED.
  void finish(std::int64_t last_step);
  // The logger: FINISHED, and wait until the peers acknowledged it.
  void announce_finished(std::int64_t last_step);

  // Throws DdsError after the writer's last samples were not acknowledged in time.
  void wait_acknowledged(eprosima::fastdds::dds::DataWriter* writer, const std::string& what);

 private:
  struct Peer {
    std::string instance;
    msg::Role role = msg::ROLE_TRAJECTORY;
    msg::State state = msg::STATE_STARTING;
    std::int64_t step = -1;
    eprosima::fastrtps::rtps::InstanceHandle_t handle;
    bool lost = false;  // its status writer lost liveliness or left
  };
  class StatusListener;

  void keep_alive_now(std::chrono::steady_clock::time_point now);
  // Prints why this service stops (at once: detection times are read from it), throws PeerError.
  [[noreturn]] void stop_because(const std::string& reason);
  void take_status();
  void check_lost();
  bool all_ready() const;
  void refuse_if_under_way() const;
  std::string startup_report(double waited_s) const;
  std::string own_unmatched() const;
  const Peer* find_peer(msg::Role role) const;

  SessionConfig config_;
  std::string instance_;
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<StatusListener> listener_;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* status_reader_ = nullptr;
  std::vector<Endpoint*> endpoints_;
  std::vector<Peer> peers_;
  std::vector<std::string> ignored_;     // second instances that tried to join the running run
  std::function<void()> idle_hook_;
  std::int64_t logger_step_ = -1;
  std::int64_t last_done_ = -1;
  std::int64_t last_step_from_[4] = {-1, -1, -1, -1};
  bool started_ = false;   // start() succeeded
  bool finished_ = false;  // the logger announced FINISHED: losing peers is normal now
  std::chrono::steady_clock::time_point delivery_deadline_{};
  std::chrono::steady_clock::time_point started_at_;
  std::chrono::steady_clock::duration assert_period_;
  std::chrono::steady_clock::time_point next_assert_{};
};

}  // namespace gyrocosim::dds
