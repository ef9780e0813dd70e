#pragma once
// gyro-monitor's logic without DDS or HTTP: its command line, what it knows of the runs it
// sees (every value from the wire checked first, as gyro-tap does), and the JSON frames the
// page is sent. main.cpp feeds it the samples its best-effort readers take; http.cpp asks it
// for frames from its own threads, so every public method takes the one mutex.
#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/federation/status.hpp"
#include "gyrocosim/stability/certificate.hpp"
#include "gyrocosim_topics.h"

namespace gyrocosim::monitor {

struct Options {
  int domain = 0;
  std::optional<std::uint64_t> run_id;  // none: every run on the domain, the page picks one
  std::string host = "127.0.0.1";       // --listen HOST:PORT
  int port = 8080;                      // 0: any free port (printed)
  std::string run_dir;                  // --run DIR: a finished run directory, no DDS
  std::string scenario;                 // --scenario FILE: the live stability certificate
  std::string assets;                   // the page's files (default: beside the program)
  std::string profile;                  // default: FASTRTPS_DEFAULT_PROFILES_FILE
  double duration_s = 0;                // 0: until a signal
  bool help = false;
};

// Throws std::invalid_argument naming the option and the value.
Options parse_options(int argc, char** argv);
std::string usage();
// True for addresses that every host on the network can reach (a warning is printed).
bool listens_on_all_interfaces(const std::string& host);

// One plotted step: t [s], alpha..delta [deg], the four torques [N m], lat, lon [deg],
// speed [m/s], course [deg].
using Point = std::array<double, 13>;
inline constexpr std::size_t kMaxPoints = 2000;  // per run: the plots' resolution

// What a page has been sent so far, kept by each of its connections.
struct Cursor {
  std::optional<std::uint64_t> run_id;  // the run shown (none yet: the runs' list only)
  bool started = false;                 // the first frame (everything so far) was sent
  std::size_t points = 0;               // points sent
  std::size_t events = 0;               // events sent
  std::uint64_t generation = 0;         // the run's history as sent (a new one resends all)
};

class Monitor {
 public:
  // scenario: the run's file, for the live certificate (nullptr: none; it is used only for
  // runs whose scenario hash is that file's).
  Monitor(const Options& options, std::unique_ptr<config::Scenario> scenario, std::uint64_t scenario_hash);

  void on_status(const federation::WireStatus& sample, const federation::WriterId& writer, double now_s);
  void on_records(const msg::RecordBatch& batch, const federation::WriterId& writer, double now_s);
  // Called every few tens of ms: rates, silent members.
  void tick(double now_s);

  // --run DIR: the run directory's tables (decimated) and its summary.json; throws
  // std::runtime_error naming the file, the line and what is wrong.
  void load_run_directory(const std::string& dir);

  // The next frame for a page (JSON): on its first call everything so far, then what is
  // new; `select` is the run the page asked for (nullptr: --run-id, else the only run).
  std::string frame(Cursor& cursor, const std::uint64_t* select, double now_s);
  // The runs on the domain (JSON array).
  std::string runs_json(double now_s);
  // Bad samples ignored so far (each sender reported once on stderr).
  std::uint64_t bad_samples();

 private:
  struct Member {
    federation::Status status;
    federation::WriterId writer;
    double heard_s = 0;
    bool silent = false;  // not heard for kSilentAfter_s (an event said so)
  };
  struct Event {
    double wall_s = 0;
    double t_s = -1;  // simulated time when it happened (-1: none yet)
    std::string kind, text;
  };
  struct Run {
    std::int64_t steps = -1;  // the run's last step N
    std::int64_t dt_ns = 0;
    std::uint64_t scenario_hash = 0;
    double first_seen_s = 0;
    std::vector<Member> members;
    std::int64_t step = -1;  // the newest record's step
    double t_s = 0;
    Point latest{};
    std::int64_t stride = 1;  // one point every stride steps, and the last step
    std::vector<Point> points;
    std::uint64_t generation = 1;
    std::deque<std::pair<double, double>> rate;  // (wall s, simulated s) over the last seconds
    double rtf = -1;
    std::vector<Event> events;
    std::int64_t events_dropped = 0;
    std::unique_ptr<stability::CertificateTracker> certificate;
    std::string certificate_unknown;  // why there is none (no --scenario, another scenario)
    bool outside_now = false;
    stability::Conditions219 margins_now{};
    std::string summary;  // --run: summary.json's text
    bool recorded = false;
  };

  Run* run_for(std::uint64_t run_id, double create_at_s);
  void bad(const char* topic, const federation::WriterId& writer, const std::string& what);
  void event(Run& run, double now_s, const std::string& kind, const std::string& text);
  void add_step(Run& run, std::int64_t step, const msg::Record& r);
  void start_certificate(Run& run);
  static std::string status_of(const Run& run);
  std::string run_json(std::uint64_t id, const Run& run, double now_s) const;
  std::string runs_json_locked(double now_s) const;

  std::mutex mutex_;
  Options options_;
  std::unique_ptr<config::Scenario> scenario_;
  std::uint64_t scenario_hash_ = 0;
  std::unique_ptr<stability::Section2> section2_;  // the scenario's, for the margins now
  std::map<std::uint64_t, Run> runs_;
  std::set<std::array<std::uint8_t, 16>> warned_;
  std::uint64_t bad_samples_ = 0;
};

// The JSON text of a string that came from the wire: escaped first (federation::escaped).
std::string wire_json(const std::string& text);

}  // namespace gyrocosim::monitor
