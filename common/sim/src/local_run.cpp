#include "gyrocosim/sim/local_run.hpp"

#include <chrono>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "gyrocosim/laws/correction_law.hpp"
#include "gyrocosim/model/gyrosphere.hpp"
#include "gyrocosim/model/plant.hpp"
#include "gyrocosim/model/time.hpp"
#include "gyrocosim/trajectory/trajectory.hpp"

namespace gyrocosim::sim {

namespace {
// gyro-sim hands its tables to the kernel every 1024 steps (one run.h5 chunk) or 100 ms:
// a crash loses at most the last 0.1 s, as the logger's; fewer, larger writes and HDF5
// flushes (the logger flushes every 64 steps to report its progress). Written on a thread
// of their own (RunTables' background): the formatting, the writes and run.h5's
// compression overlap the next steps' physics.
constexpr std::int64_t kFlushRows = 1024;
}  // namespace

output::RunSummary run_local(const config::Scenario& scenario, const std::string& out_dir) {
  const auto wall_start = std::chrono::steady_clock::now();
  std::filesystem::create_directories(out_dir);
  const trajectory::Trajectory vehicle(scenario);
  auto law = laws::make_law(scenario);
  const auto& g = scenario.gyrosphere;
  auto plant = model::make_plant(g.model, g.params, scenario.earth, g.initial, g.solver);

  output::SummaryFile summary_file(out_dir, scenario);  // first: its space is reserved
  std::optional<output::RunTables> tables;
  output::RunSummary summary;
  summary.mode = "local";
  summary.steps = scenario.cosim.steps;
  const std::int64_t n = scenario.cosim.steps;
  const std::int64_t dt_ns = scenario.cosim.dt_ns;

  try {
    tables.emplace(out_dir, scenario, kFlushRows, /*background=*/true);
    for (std::int64_t k = 0; k <= n; ++k) {
      const double t = model::step_time_s(k, dt_ns);
      const model::VehicleState veh = vehicle.at(k);
      const model::Instruments ins = vehicle.instruments(k, veh, scenario.vehicle.instruments);
      const model::GyroAngles x = plant->state();
      const model::Measurement meas = model::measure(x, veh.course);
      const model::Torques tq = law->torques(meas, ins, t);
      laws::check_finite(tq, law->name(), t);

      tables->truth(k, t, x);
      tables->measurement(k, t, meas);
      tables->torques(k, t, tq);
      tables->vehicle(k, t, veh);
      // Zero-order hold: the torques computed at t_k act over [t_k, t_k + dt).
      if (k < n) plant->advance(veh, tq, scenario.cosim.dt);
    }
  } catch (const std::exception& e) {
    summary.status = "failed";
    summary.error = e.what();
  }
  if (tables) tables->close(summary.status, summary.error);
  summary.take_tables(tables ? &*tables : nullptr, scenario);
  summary.samples_per_topic["records"] = summary.rows();  // as the distributed logger counts: one per step
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::string then;  // the run's own error first, then what could not be written after it
  try {
    summary_file.write(scenario, summary);
  } catch (const output::WriteError& e) {
    if (summary.status != "failed") throw;
    then = std::string("; then: ") + e.what();
  }
  if (summary.status == "failed") {
    throw std::runtime_error("run failed (the tables end at step " + std::to_string(summary.last_step) +
                             "): " + summary.error + then);
  }
  return summary;
}

}  // namespace gyrocosim::sim
