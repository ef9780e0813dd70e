#pragma once
// What gyro-tap's and gyro-monitor's main() share: the command line (a usage error exits
// kExitUsage with the usage), --help, the signal handlers and the crash report, and every error as one message
// and kExitFailed with a bounded teardown.
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "gyrocosim/config/exit_codes.hpp"
#include "gyrocosim/dds/crash_report.hpp"
#include "gyrocosim/dds/exit.hpp"
#include "gyrocosim/dds/session.hpp"

namespace gyrocosim::dds {

// `parse(argc, argv)` returns the options (with a `help` flag) or throws
// std::invalid_argument; `usage()` is the usage text; `run(options)` returns the exit code.
template <class Parse, class Usage, class Run>
int observer_main(int argc, char** argv, const char* program, const Parse& parse, const Usage& usage, const Run& run) {
  name_exit_watchdog(program);
  decltype(parse(argc, argv)) options;
  try {
    options = parse(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::cerr << program << ": " << e.what() << "\n" << usage() << "\n";
    return kExitUsage;
  }
  if (options.help) {
    std::cout << usage() << "\n";
    return kExitOk;
  }
  install_signal_handlers();
  install_crash_report(program);
  try {
    return run(options);
  } catch (const std::exception& e) {
    arm_exit_watchdog(kExitFailed);
    std::cerr << program << ": " << e.what() << "\n";
    return kExitFailed;
  }
}

}  // namespace gyrocosim::dds
