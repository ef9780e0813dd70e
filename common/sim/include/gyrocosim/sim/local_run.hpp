#pragma once
// The single-process runner: the same cores as the services, in one loop, without DDS.
// It is the reference for the distributed run: same files, bit for bit.
#include <string>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/output/run_directory.hpp"

namespace gyrocosim::sim {

// Runs the scenario, writes the run directory `out_dir` (created if needed) and returns
// the summary it wrote. Errors (singularity, bad law output) are recorded in summary.json
// with status "failed" and rethrown; the rows up to the failure stay on disk.
output::RunSummary run_local(const config::Scenario& scenario, const std::string& out_dir);

}  // namespace gyrocosim::sim
