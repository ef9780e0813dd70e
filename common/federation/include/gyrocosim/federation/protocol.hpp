#pragma once
// The rules of the lockstep protocol on the status topic, without any middleware: the
// DDS adapter (services/dds Session) hands it every Status sample, every status writer
// lost and the clock, and does what it says. Each call returns an Action; nothing here
// blocks, sends or throws.
//
// membership  the four loop roles, one instance each (program@host:pid). A sample from a
//             writer is checked first: protocol version, run id and scenario hash must be
//             this service's (else: refuse, the run cannot go on with it), then its
//             fields (check_status: else ignored, with one warning per writer). A second
//             instance of a role is refused before the start (this service stops with an
//             error naming both instances) and ignored once the run has started (it
//             refuses itself, seeing its role taken).
// start-up    READY once this service's own endpoints have matched; start when every
//             other role is READY (or further) and the state of every status writer
//             matched is known (a second instance that joins late must see the holder of
//             its role before it can take the others' READY for an invitation); refuse
//             if the logger has already recorded a step (the run is under way); after
//             peer_timeout, fail naming the roles never seen or not ready.
// window      the logger's progress (RUNNING/FINISHED with its last written step) bounds
//             how far the plant (kPlantLead) and the trajectory (kTrajectoryLead) may run
//             ahead, so that no history grows without bound.
// faults      a peer's FAILED or STOPPED stops this service (the first failure is passed
//             on unchanged); a member whose status writer loses liveliness, or leaves
//             before FINISHED, is lost and stops it too, except that a member that
//             announced DONE may leave (it had every sample acknowledged) and that
//             nothing is lost once the logger announced FINISHED.
// end         DONE, then wait for the logger's FINISHED.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gyrocosim/federation/status.hpp"

namespace gyrocosim::federation {

inline constexpr std::int64_t kProgressInterval = 32;
inline constexpr std::int64_t kPlantLead = 256;
inline constexpr std::int64_t kTrajectoryLead = 512;

struct ProtocolConfig {
  Role role = Role::trajectory;
  std::string instance;  // this service's program@host:pid
  std::uint32_t protocol_version = 0;
  std::uint64_t run_id = 0;
  std::uint64_t scenario_hash = 0;
  std::int64_t steps = 0;  // the run's last step N
  int domain = 0;          // for messages
  double peer_timeout_s = 30.0;
  double liveliness_timeout_s = 5.0;
};

// What the adapter must do after an event.
struct Action {
  enum Kind {
    none,
    warn,    // print `text` (a sample ignored); go on
    refuse,  // this service cannot take part: stop with `text`, leaving the run untouched
    fail,    // this service fails (start-up timed out): stop with `text` as its own error
    stop,    // a peer failed or was lost: stop with `text`, passed on as the cause
  } kind = none;
  std::string text;
};

// What start-up does next.
struct StartupStep {
  bool announce_ready = false;  // announce READY now (once)
  bool start = false;           // every member is ready: the run starts
  Action action;                // refuse (the run is under way) or fail (the timeout's report)
};

class Protocol {
 public:
  using Clock = std::chrono::steady_clock;

  explicit Protocol(ProtocolConfig config);

  // A status sample of `writer` (never this service's own writer).
  Action on_status(const WireStatus& sample, const WriterId& writer);
  // A status writer lost its liveliness (`liveliness`) or left the domain.
  Action on_writer_lost(const WriterId& writer, bool liveliness);

  // Start-up, called repeatedly from `now`: whether this service's endpoints have all
  // matched (`own_unmatched` empty, else what is missing) and how many status writers its
  // reader has matched (its own included).
  void begin_startup(Clock::time_point now);
  StartupStep startup(Clock::time_point now, const std::string& own_unmatched, std::size_t status_writers);
  bool started() const { return started_; }

  // The flow-control window: whether this service may work on `step` now.
  bool window_open(std::int64_t step) const;
  std::int64_t logger_step() const { return logger_step_; }
  bool finished() const { return finished_; }
  // The logger itself: it announced FINISHED (losing peers is normal from now on).
  void mark_finished() { finished_ = true; }

  // Whether every other member is gone or has said why it stopped, finished or is DONE
  // (the logger after a failure: it has what they delivered).
  bool others_settled() const;
  // After a failure: a sample or a loss only updates what is known, nothing is refused.
  void note_after_failure(const WireStatus& sample, const WriterId& writer);
  void note_lost_after_failure(const WriterId& writer);

  // The member that has `role`, if known, and whether `writer` is in its participant
  // (a data sample of a second instance is discarded, never mixed in).
  bool from_member(Role role, const WriterId& writer) const;
  // The last step received from `role` on a data topic and this service's last completed
  // step: both named when a peer is lost or this one stops.
  void note_received(Role from, std::int64_t step) { last_step_from_[static_cast<int>(from)] = step; }
  void step_done(std::int64_t step) { last_done_ = step; }
  std::int64_t last_done() const { return last_done_; }

 private:
  struct Peer {
    std::string instance;
    Role role = Role::trajectory;
    State state = State::starting;
    std::int64_t step = -1;
    WriterId writer;
    bool lost = false;
  };
  const Peer* find(Role role) const;
  Peer* find_writer(const WriterId& writer);
  bool seen(const WriterId& writer) const;
  bool all_ready(std::size_t status_writers) const;
  Action refuse_if_under_way() const;
  std::string startup_report(double waited_s, const std::string& own_unmatched) const;
  std::string hex(std::uint64_t value) const;

  ProtocolConfig config_;
  std::vector<Peer> peers_;
  std::vector<WriterId> writers_;   // every status writer a sample came from
  std::vector<WriterId> warned_;    // writers of a bad sample, warned about once
  std::vector<WriterId> ignored_;   // second instances that tried to join the running run
  std::int64_t logger_step_ = -1;
  std::int64_t last_done_ = -1;
  std::int64_t last_step_from_[4] = {-1, -1, -1, -1};
  bool ready_announced_ = false;
  bool started_ = false;
  bool finished_ = false;
  Clock::time_point begin_{};
};

}  // namespace gyrocosim::federation
