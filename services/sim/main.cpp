// gyro-sim: the co-simulation in one process, without DDS. The reference for the
// distributed run (same files, bit for bit) and the performance baseline.
//   gyro-sim SCENARIO.yaml --out DIR [--plots]
//   gyro-sim SCENARIO.yaml --print-lease   (cosim.liveliness_timeout in seconds, for
//                                           deploy/run.sh: the file is parsed only here)
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/config/exit_codes.hpp"
#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/output/run_directory.hpp"
#include "gyrocosim/sim/local_run.hpp"

namespace {
int usage(const char* why) {
  std::cerr << "gyro-sim: " << why << "\nusage: gyro-sim SCENARIO.yaml --out DIR [--plots]\n"
            << "       gyro-sim SCENARIO.yaml --print-lease   (print cosim.liveliness_timeout [s] and exit)\n";
  return gyrocosim::kExitUsage;
}
}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, out_dir;
  bool plots = false, print_lease = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--out") {
      if (i + 1 >= argc) return usage("--out needs a directory");
      out_dir = argv[++i];
    } else if (arg == "--plots") {
      plots = true;
    } else if (arg == "--print-lease") {
      print_lease = true;
    } else if (arg == "-h" || arg == "--help") {
      return usage("help");
    } else if (!arg.empty() && arg[0] == '-') {
      return usage(("unknown option " + arg).c_str());
    } else if (scenario_path.empty()) {
      scenario_path = arg;
    } else {
      return usage(("unexpected argument " + arg).c_str());
    }
  }
  if (scenario_path.empty()) return usage("missing SCENARIO.yaml");
  if (out_dir.empty() && !print_lease) return usage("missing --out DIR");
  try {
    const auto scenario = gyrocosim::config::load_scenario(scenario_path);
    if (print_lease) {
      std::printf("%.17g\n", scenario.cosim.liveliness_timeout);
      return gyrocosim::kExitOk;
    }
    const auto summary = gyrocosim::sim::run_local(scenario, out_dir);
    if (plots) gyrocosim::output::make_plots(out_dir, summary.certificate);
    std::printf("gyro-sim: %s: %lld steps, %.3f s simulated in %.3f s wall (%.0f steps/s); max |alpha| %.6g deg, final alpha %.6g deg\n",
                scenario.name.c_str(), static_cast<long long>(summary.steps), summary.simulated_s(scenario.cosim.dt_ns), summary.wall_s,
                summary.wall_s > 0 ? static_cast<double>(summary.steps) / summary.wall_s : 0.0,
                summary.alpha.max_abs_alpha_deg, summary.alpha.final_alpha_deg);
    return gyrocosim::kExitOk;
  } catch (const gyrocosim::config::ConfigError& e) {
    std::cerr << "gyro-sim: configuration error: " << e.what() << "\n";
    return gyrocosim::kExitFailed;
  } catch (const std::exception& e) {
    std::cerr << "gyro-sim: " << e.what() << "\n";
    return gyrocosim::kExitFailed;
  }
}
