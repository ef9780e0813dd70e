#pragma once
// The co-simulation protocol around the data topics, on the status topic
// ("gyrocosim/status": reliable, TRANSIENT_LOCAL, one sample per service kept). Its rules
// (membership, start-up in any order, refusals, the flow-control window, failures and
// lost peers, the end of run) are federation::Protocol's (common/federation); this is its
// Fast DDS adapter: it feeds the protocol the status samples, the lost status writers and
// the clock, and does what the protocol says (announce, start, throw).
//
// each step see services/*/main.cpp: every sample carries run id and step, and a service
//           takes step k of a topic only after step k-1 (a gap, a repeat, another run or
//           a non-finite value is an error naming topic, step and field).
// liveness  MANUAL_BY_TOPIC liveliness on the status writer, asserted by the main
//           thread's waits, takes and writes (lease cosim.liveliness_timeout): every
//           quarter lease the service announces its state again (RUNNING with its last
//           step once the run is under way), which asserts it and lets an observer that
//           joins late see every member within a quarter lease.
// faults    a service that fails announces FAILED with the reason; one that stops
//           because of another announces STOPPED passing the first failure on
//           unchanged. A service that fails itself gives what it wrote up to 1 s to be
//           acknowledged (so the logger records it: deliver_before_teardown).
// runs      every endpoint lives in the partition of its run id (run_partition): runs
//           on one domain never see each other's samples. Should a second instance of a
//           role get past start-up all the same (discovery showed it the others before
//           the instance that has its role), the readers take samples only from the
//           participants of the run's members (from_member).
// identity  with DDS Security on, a Status is taken as the word of a role only from a
//           writer in the partition role_partition(role), which only that role's identity
//           may publish in (participant.hpp): the logger's valid identity claiming to be
//           the plant is ignored with one warning per writer, and the run goes on. Data
//           samples are covered too: each data topic is granted to one identity only, and
//           from_member ties a sample to the participant whose Status was so checked.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "gyrocosim/dds/participant.hpp"
#include "gyrocosim/dds/topics.hpp"
#include "gyrocosim/federation/protocol.hpp"

namespace gyrocosim::dds {

inline constexpr std::uint32_t kProtocolVersion = 4;
inline constexpr const char* kStatusTopic = "gyrocosim/status";
using federation::kPlantLead;
using federation::kProgressInterval;
using federation::kTrajectoryLead;
// Samples every data history must be able to hold (the largest lead plus one report).
inline constexpr std::int32_t kMinHistoryDepth = static_cast<std::int32_t>(kTrajectoryLead + 2 * kProgressInterval);
// How long a wait sleeps before it looks again at faults and signals.
inline constexpr std::chrono::milliseconds kWaitSlice{50};

// "program@host:pid", at most 63 characters: how a participant names itself in its Status.
std::string instance_name(const std::string& program);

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

  void add(Endpoint* endpoint);
  void remove(Endpoint* endpoint);

  // The start-up handshake. Throws DdsError (timeout, naming the missing services),
  // PeerError (a peer failed) or Interrupted.
  void start();
  std::chrono::steady_clock::time_point started_at() const { return started_at_; }

  // Reads the status topic; throws PeerError if a peer failed or was lost, Interrupted
  // on a signal, Refused on another run, protocol version or scenario.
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

  // Flow control, the one rule for every service: whether it may work on `step` now
  // (the plant and the trajectory stay within their lead of the logger's progress).
  bool window_open(std::int64_t step) const { return protocol_.window_open(step); }
  // Blocks until window_open(step).
  void wait_for_window(std::int64_t step);
  // Called (from a Fast DDS thread; it must not block) when a status sample arrives: the
  // step loop's main thread, blocked on the window, looks again at once.
  void set_status_arrival_hook(std::function<void()> hook);
  // Whether a data sample's writer belongs to the participant of the service that has
  // `role` in this run: a second instance that got past start-up all the same (a race of
  // discovery) has its samples discarded, never mixed in.
  bool from_member(msg::Role role, const eprosima::fastrtps::rtps::InstanceHandle_t& publication) const;
  // Data readers record what they received, to name the last step of a lost peer.
  void note_received(msg::Role from, std::int64_t step) { protocol_.note_received(to_role(from), step); }
  // The last step this service completed, reported with a failure.
  void step_done(std::int64_t step) { protocol_.step_done(step); }
  std::int64_t last_done() const { return protocol_.last_done(); }
  // The message a service adds to its own error: the last step it completed.
  std::string progress_note() const;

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
  class StatusListener;

  static federation::Role to_role(msg::Role role) { return static_cast<federation::Role>(role); }
  void keep_alive_now(std::chrono::steady_clock::time_point now);
  void write_status(msg::State state, std::int64_t step, const std::string& message);
  // Does what the protocol said: prints a warning, or throws (stop_because for a peer).
  void act(const federation::Action& action);
  // Prints why this service stops (at once: detection times are read from it), throws PeerError.
  [[noreturn]] void stop_because(const std::string& reason);
  void take_status();
  // Secure: the Status's claimed role is its writer's (identity above); false if it is not
  // (warned once per writer) or its writer is not discovered yet (then `known` is false).
  bool speaks_for_its_role(const msg::Status& status, const eprosima::fastrtps::rtps::InstanceHandle_t& writer,
                           bool& known);
  void check_lost();
  std::size_t status_writers_matched() const;
  std::string own_unmatched() const;

  SessionConfig config_;
  std::string instance_;
  federation::Protocol protocol_;
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<StatusListener> listener_;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* status_reader_ = nullptr;
  std::vector<Endpoint*> endpoints_;
  // Secure: samples whose writer's discovery has not been seen yet, taken again at the next
  // poll in the order they came; and the writers warned about for speaking for another role.
  std::deque<std::pair<msg::Status, eprosima::fastrtps::rtps::InstanceHandle_t>> unverified_;
  std::vector<federation::WriterId> impostors_;
  std::function<void()> idle_hook_;
  // What this service last announced, said again every quarter lease.
  std::optional<msg::State> announced_;
  std::int64_t announced_step_ = -1;
  std::string announced_message_;
  std::chrono::steady_clock::time_point delivery_deadline_{};
  std::chrono::steady_clock::time_point started_at_;
  std::chrono::steady_clock::duration assert_period_;
  std::chrono::steady_clock::time_point next_assert_{};
};

}  // namespace gyrocosim::dds
