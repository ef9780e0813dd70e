#include "gyrocosim/dds/service.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/dds/command_line.hpp"
#include "gyrocosim/dds/crash_report.hpp"
#include "gyrocosim/dds/error.hpp"
#include "gyrocosim/dds/exit.hpp"
#include "gyrocosim/dds/participant.hpp"
#include "gyrocosim/model/time.hpp"

namespace gyrocosim::dds {

std::string usage(const std::string& program, bool logger) {
  std::string text = "usage: " + program + " SCENARIO.yaml [--domain N] [--run-id ID] [--peer-timeout S]"
                     " [--profile FILE]";
  if (logger) text += " --out DIR [--progress]";
  text += "\n       " + program + " SCENARIO.yaml --check   (validate the scenario file and exit)";
  return text;
}

Options parse_options(int argc, char** argv, bool logger) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--domain") {
      options.domain = static_cast<int>(parse_integer(arg, value_of(argc, argv, i), 0, 232));
    } else if (arg == "--run-id") {
      options.run_id = parse_run_id(value_of(argc, argv, i));
    } else if (arg == "--peer-timeout") {
      options.peer_timeout = parse_seconds(arg, value_of(argc, argv, i));
    } else if (arg == "--profile") {
      options.profile = value_of(argc, argv, i);
    } else if (logger && arg == "--out") {
      options.out_dir = value_of(argc, argv, i);
    } else if (logger && arg == "--progress") {
      options.progress = true;
    } else if (arg == "--check") {
      options.check = true;
    } else if (!arg.empty() && arg[0] == '-') {
      throw std::invalid_argument("unknown option " + arg);
    } else if (options.scenario_path.empty()) {
      options.scenario_path = arg;
    } else {
      throw std::invalid_argument("more than one scenario file: " + options.scenario_path + " and " + arg);
    }
  }
  if (options.scenario_path.empty()) throw std::invalid_argument("no scenario file given");
  if (logger && options.out_dir.empty() && !options.check) throw std::invalid_argument("--out DIR is required");
  return options;
}

int service_main(int argc, char** argv, msg::Role role, const char* program, const ServiceBody& body) {
  const bool logger = role == msg::ROLE_LOGGER;
  Options options;
  try {
    options = parse_options(argc, argv, logger);
  } catch (const std::invalid_argument& e) {
    std::cerr << program << ": " << e.what() << "\n" << usage(program, logger) << "\n";
    return kExitUsage;
  }
  config::Scenario scenario;
  try {
    scenario = config::load_scenario(options.scenario_path, config::kCosimSections);
  } catch (const config::ConfigError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitFailed;
  }
  if (options.check) {
    std::cout << program << ": " << options.scenario_path << ": scenario '" << scenario.name << "' is valid ("
              << scenario.cosim.steps << " steps, liveliness timeout " << scenario.cosim.liveliness_timeout << " s)\n";
    return 0;
  }
  install_signal_handlers();
  install_crash_report(program);
  name_exit_watchdog(program);

  SessionConfig config;
  config.role = role;
  config.program = program;
  config.domain = options.domain;
  config.scenario_hash = fnv1a64(scenario.yaml_text);
  config.run_id = options.run_id.value_or(config.scenario_hash);
  config.steps = scenario.cosim.steps;
  config.dt_ns = scenario.cosim.dt_ns;
  config.peer_timeout = options.peer_timeout.value_or(scenario.cosim.peer_timeout);
  config.liveliness_timeout = scenario.cosim.liveliness_timeout;

  std::unique_ptr<Session> session;
  try {
    load_profiles(options.profile);
    session = std::make_unique<Session>(config);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitFailed;
  }

  // What this service had done is added to its own message; the reason passed on to the
  // peers stays unchanged, so that every service quotes the first failure as it was.
  const int code = [&]() {
    try {
      ServiceContext context{scenario, options, *session};
      body(context);
      return 0;
    } catch (const PeerError& e) {
      // Already said when it was detected (Session::stop_because).
      session->announce_failure(e.what(), true);
      return kExitPeerFailed;
    } catch (const Interrupted& e) {
      std::cerr << program << ": " << e.what() << session->progress_note() << "\n";
      session->announce_failure(std::string(program) + ": " + e.what(), false);
      return kExitSignalBase + e.signal_number();
    } catch (const std::exception& e) {
      std::cerr << program << ": " << e.what() << session->progress_note() << "\n";
      session->announce_failure(std::string(program) + ": " + e.what(), false);
      return kExitFailed;
    }
  }();
  // The run is over and what it recorded is on disk; the participant's teardown follows.
  arm_exit_watchdog(code);
  set_exit_watchdog_code(code);
  session.reset();
  return code;
}

std::chrono::steady_clock::time_point Pacer::due(std::int64_t step) const {
  if (pace_.kind == config::PaceKind::fast) return std::chrono::steady_clock::time_point::min();
  const double factor = pace_.kind == config::PaceKind::realtime ? 1.0 : pace_.factor;
  const double t = model::step_time_s(step, session_.config().dt_ns);
  return session_.started_at() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(t / factor));
}

}  // namespace gyrocosim::dds
