#pragma once
// What every service's main() shares: the command line, loading the scenario, the
// session, and turning every way out into a message and an exit code (exit.hpp).
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/dds/exit.hpp"
#include "gyrocosim/dds/session.hpp"

namespace gyrocosim::dds {

struct Options {
  std::string scenario_path;
  int domain = 0;
  std::optional<std::uint64_t> run_id;   // default: derived from the scenario hash
  std::optional<double> peer_timeout;    // default: cosim.peer_timeout
  std::string profile;                   // default: FASTRTPS_DEFAULT_PROFILES_FILE
  std::string out_dir;                   // logger only
  bool progress = false;                 // logger only
  bool check = false;                    // --check: validate the scenario, exit 0 or 1, no DDS
};

// Throws std::invalid_argument naming the bad option or value.
Options parse_options(int argc, char** argv, bool logger);
std::string usage(const std::string& program, bool logger);

struct ServiceContext {
  const config::Scenario& scenario;
  const Options& options;
  Session& session;
};

using ServiceBody = std::function<void(ServiceContext&)>;

// Parses, loads, creates the session, runs `body` (which calls session.start(), its step
// loop and session.finish()); reports any error on stderr and to the peers.
int service_main(int argc, char** argv, msg::Role role, const char* program, const ServiceBody& body);

// cosim.pace: when each step may start, so that simulated time stays <= factor * wall time
// since the start (fast: at once). The plant's step loop waits for it.
class Pacer {
 public:
  Pacer(const config::Pace& pace, const Session& session) : pace_(pace), session_(session) {}
  // When step `step` may start (the distant past when the pace is fast).
  std::chrono::steady_clock::time_point due(std::int64_t step) const;

 private:
  config::Pace pace_;
  const Session& session_;
};

}  // namespace gyrocosim::dds
