#pragma once
// gyro-tap's logic without DDS: its command line, what it knows of the runs it sees
// (every value from the wire checked first), and what it prints. main.cpp feeds it the
// samples its best-effort readers take and the clock; tap_test.cpp drives it directly.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "gyrocosim/federation/status.hpp"
#include "gyrocosim_topics.h"

namespace gyrocosim::tap {

struct Options {
  int domain = 0;
  std::optional<std::uint64_t> run_id;  // none: list the runs on the domain
  std::int64_t every = 0;               // report every N steps (0: once per second)
  bool csv = false;
  bool status_topic = false;            // --topic status: every status sample as it arrives
  std::string profile;                  // default: FASTRTPS_DEFAULT_PROFILES_FILE
  double duration_s = 0;                // 0: until FINISHED or a signal
  bool help = false;
};

// Throws std::invalid_argument naming the option and the value.
Options parse_options(int argc, char** argv);
std::string usage();

// What the tap knows and prints. Times are wall seconds since the tap started.
class Tap {
 public:
  Tap(const Options& options, std::ostream& out, std::ostream& err);

  void on_status(const msg::Status& sample, const federation::WriterId& writer, double now_s);
  void on_records(const msg::RecordBatch& batch, const federation::WriterId& writer, double now_s);
  // Called often (every few tens of ms): prints what is due.
  void tick(double now_s);
  // The logger of the run watched (--run-id) said FINISHED, and the tick after it printed
  // the last report.
  bool finished() const { return finished_; }
  // Bad samples ignored so far (each sender reported once).
  std::uint64_t bad_samples() const { return bad_samples_; }

 private:
  struct Member {
    federation::Status status;
    federation::WriterId writer;
    double heard_s = 0;  // when its last sample came
  };
  struct Latest {  // the last step of the records, with alpha..delta [rad]
    std::int64_t step = -1;
    double t_s = 0;
    double angles[4] = {0, 0, 0, 0};
  };
  struct Run {
    std::int64_t steps = -1;   // the run's last step N, from its members' status
    std::int64_t dt_ns = 0;    // from a records batch that does not start at step 0
    std::vector<Member> members;
    Latest latest;
    double rtf = -1;           // over the last second; < 0 unknown
    double rate_wall_s = -1;   // where the last second began
    double rate_t_s = 0;
    std::int64_t next_every = 0;  // --every: the next step to report
  };

  // The run of that id; a new one if create_at_s >= 0 (forgetting runs gone by then if
  // kMaxRuns are kept), nullptr if unknown or no room.
  Run* run_for(std::uint64_t run_id, double create_at_s = -1);
  // Every member silent for kGoneAfter_s.
  static bool gone(const Run& run, double now_s);
  void bad(const char* topic, const federation::WriterId& writer, const std::string& sender,
           const std::string& what);
  std::string sender_name(const federation::WriterId& writer) const;
  void take_element(Run& run, std::uint64_t run_id, const msg::RecordBatch& batch, std::size_t i, double now_s);
  void report(std::uint64_t run_id, Run& run, const Latest& at, double now_s);
  void list(double now_s);
  void print_status(const federation::Status& s, double now_s);
  void header();

  Options options_;
  std::ostream& out_;
  std::ostream& err_;
  std::map<std::uint64_t, Run> runs_;
  std::set<std::array<std::uint8_t, 16>> warned_;  // senders of a bad sample, reported once
  std::uint64_t bad_samples_ = 0;
  double next_report_s_ = 1.0;
  bool header_done_ = false;
  bool finish_pending_ = false;  // FINISHED seen: the next tick prints the last report
  bool finished_ = false;
};

}  // namespace gyrocosim::tap
