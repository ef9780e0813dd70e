// gyro-bench-kernels: Google Benchmark of the in-process kernels of one co-simulation
// step, on the default scenario's parameters at its dt (0.1 s):
//   BM_PlantAdvance   the plant's advance() over one step (CVODE), replaying the inputs
//                     of the default scenario's closed loop so the states are the real ones
//   BM_LawTorques     the correction law's torques() per call
//   BM_TrajectoryAt   the vehicle's motion at one step
//   BM_FormatRow      one CSV row (4 numbers) formatted to a string
//   BM_TablesStep     the four rows of one step written through RunTables (real files,
//                     the logger's and gyro-sim's output path; items/s = rows/s)
//   BM_CertificateStep  the stability certificate's evaluation of (2.19) at one step's
//                     vehicle state (CertificateTracker::add, as gyro-sim and the logger call it)
// GYROCOSIM_BENCH_SCENARIO=FILE picks another scenario.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/laws/correction_law.hpp"
#include "gyrocosim/model/gyrosphere.hpp"
#include "gyrocosim/model/plant.hpp"
#include "gyrocosim/model/time.hpp"
#include "gyrocosim/output/csv_writer.hpp"
#include "gyrocosim/output/run_directory.hpp"
#include "gyrocosim/stability/certificate.hpp"
#include "gyrocosim/trajectory/trajectory.hpp"

namespace {

using namespace gyrocosim;

const config::Scenario& scenario() {
  static const config::Scenario s = [] {
    const char* env = std::getenv("GYROCOSIM_BENCH_SCENARIO");
    const std::string path = env != nullptr ? env : GYROCOSIM_SOURCE_DIR "/deploy/scenarios/default.yaml";
    return config::load_scenario(path);
  }();
  return s;
}

std::unique_ptr<model::Plant> new_plant() {
  const auto& g = scenario().gyrosphere;
  return model::make_plant(g.model, g.params, scenario().earth, g.initial, g.solver);
}

// The inputs of every step of the scenario's closed loop, as gyro-sim computes them.
struct ClosedLoop {
  std::vector<model::VehicleState> motion;
  std::vector<model::Instruments> instruments;
  std::vector<model::Measurement> measured;
  std::vector<model::Torques> torques;
};

const ClosedLoop& closed_loop() {
  static const ClosedLoop loop = [] {
    const config::Scenario& s = scenario();
    const trajectory::Trajectory path(s);
    auto law = laws::make_law(s);
    auto plant = new_plant();
    ClosedLoop l;
    for (std::int64_t k = 0; k < s.cosim.steps; ++k) {
      const double t = model::step_time_s(k, s.cosim.dt_ns);
      l.motion.push_back(path.at(k));
      l.instruments.push_back(trajectory::instruments(l.motion.back(), s.vehicle.instruments));
      l.measured.push_back(model::measure(plant->state(), l.motion.back().course));
      l.torques.push_back(law->torques(l.measured.back(), l.instruments.back(), t));
      plant->advance(l.motion.back(), l.torques.back(), s.cosim.dt);
    }
    return l;
  }();
  return loop;
}

void BM_PlantAdvance(benchmark::State& state) {
  const ClosedLoop& loop = closed_loop();
  const double dt = scenario().cosim.dt;
  auto plant = new_plant();
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == loop.motion.size()) {  // end of the flight: start it again
      state.PauseTiming();
      plant = new_plant();
      k = 0;
      state.ResumeTiming();
    }
    plant->advance(loop.motion[k], loop.torques[k], dt);
    benchmark::DoNotOptimize(plant->state());
    ++k;
  }
}
BENCHMARK(BM_PlantAdvance)->Unit(benchmark::kMicrosecond);

void BM_LawTorques(benchmark::State& state) {
  const ClosedLoop& loop = closed_loop();
  auto law = laws::make_law(scenario());
  const std::int64_t dt_ns = scenario().cosim.dt_ns;
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == loop.measured.size()) k = 0;
    const model::Torques out =
        law->torques(loop.measured[k], loop.instruments[k], model::step_time_s(static_cast<std::int64_t>(k), dt_ns));
    benchmark::DoNotOptimize(out);
    ++k;
  }
}
BENCHMARK(BM_LawTorques)->Unit(benchmark::kNanosecond);

void BM_TrajectoryAt(benchmark::State& state) {
  const trajectory::Trajectory path(scenario());
  const std::int64_t steps = scenario().cosim.steps;
  std::int64_t k = 0;
  for (auto _ : state) {
    if (k > steps) k = 0;
    benchmark::DoNotOptimize(path.at(k));
    ++k;
  }
}
BENCHMARK(BM_TrajectoryAt)->Unit(benchmark::kNanosecond);

void BM_FormatRow(benchmark::State& state) {
  const ClosedLoop& loop = closed_loop();
  const std::int64_t dt_ns = scenario().cosim.dt_ns;
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == loop.torques.size()) k = 0;
    const model::Torques& m = loop.torques[k];
    const double values[] = {m.m_zeta, m.m_xstar, m.m_z, m.m_y1};
    const auto step = static_cast<std::int64_t>(k);
    std::string row = output::format_row(step, model::step_time_s(step, dt_ns), values, 4);
    benchmark::DoNotOptimize(row.data());
    ++k;
  }
}
BENCHMARK(BM_FormatRow)->Unit(benchmark::kNanosecond);

void BM_TablesStep(benchmark::State& state) {
  const ClosedLoop& loop = closed_loop();
  const std::int64_t dt_ns = scenario().cosim.dt_ns;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("gyro-bench-tables-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto tables = std::make_unique<output::RunTables>(dir.string(), scenario());
  std::size_t k = 0;
  model::GyroAngles x;
  for (auto _ : state) {
    if (k == loop.motion.size()) {  // keep the files small: start them again
      state.PauseTiming();
      tables->close();
      tables = std::make_unique<output::RunTables>(dir.string(), scenario());
      k = 0;
      state.ResumeTiming();
    }
    const auto step = static_cast<std::int64_t>(k);
    const double t = model::step_time_s(step, dt_ns);
    x.beta = loop.measured[k].beta;
    x.gamma = loop.measured[k].gamma;
    tables->truth(step, t, x);
    tables->measurement(step, t, loop.measured[k]);
    tables->torques(step, t, loop.torques[k]);
    tables->vehicle(step, t, loop.motion[k]);
    ++k;
  }
  tables->close();
  tables.reset();
  std::filesystem::remove_all(dir);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 4);
}
BENCHMARK(BM_TablesStep)->Unit(benchmark::kMicrosecond);

void BM_CertificateStep(benchmark::State& state) {
  const ClosedLoop& loop = closed_loop();
  const std::int64_t dt_ns = scenario().cosim.dt_ns;
  stability::CertificateTracker tracker(scenario());
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == loop.motion.size()) k = 0;
    tracker.add(model::step_time_s(static_cast<std::int64_t>(k), dt_ns), loop.motion[k]);
    ++k;
  }
  benchmark::DoNotOptimize(tracker.certificate().steps_outside);
  if (!tracker.certificate().applies) state.SkipWithError("the certificate does not apply to this scenario's law");
}
BENCHMARK(BM_CertificateStep)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
