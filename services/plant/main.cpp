// gyro-plant: the gyrosphere on its stabilised platform. At step k it publishes what the
// platform measures (the correction computer's input), waits for the torques computed
// from that measurement, and integrates (1.1) over [t_k, t_k + dt) with them held, using
// the true motion of step k. Step k's record (motion, true state, measurement, torques:
// the logger's input) joins a batch of up to 32 consecutive steps (topic records), which
// goes out once full, after a measurement (off the closed loop's path), or before the
// plant waits for anything but the torques, at the end, when the integration fails, and
// whenever the main thread goes to wait (at least every 50 ms). It also keeps the pace
// (cosim.pace) and stays at most kPlantLead steps ahead of the logger. The step runs
// where its last input lands (dds::StepLoop): usually the torques.
#include <chrono>
#include <exception>
#include <functional>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <optional>

#include "gyrocosim/dds/endpoints.hpp"
#include "gyrocosim/dds/service.hpp"
#include "gyrocosim/dds/step_loop.hpp"
#include "gyrocosim/dds/step_times.hpp"
#include "gyrocosim/model/gyrosphere.hpp"
#include "gyrocosim/model/plant.hpp"

namespace gyrocosim {
namespace {

void run(dds::ServiceContext& context) {
  using Clock = dds::StepLoop::Clock;
  const config::Scenario& scenario = context.scenario;
  dds::Session& session = context.session;
  const config::GyrosphereConfig& gyro = scenario.gyrosphere;
  auto plant = model::make_plant(gyro.model, gyro.params, scenario.earth, gyro.initial, gyro.solver);
  dds::StepLoop loop(session);  // before the endpoints: outlives them
  dds::BatchReader<msg::VehicleBatch> vehicle(session);
  dds::Reader<msg::Torques> torques(session);
  dds::Writer<msg::Measurement> measurements(session, msg::ROLE_CORRECTION);
  dds::BatchWriter<msg::RecordBatch> records(session, msg::ROLE_LOGGER);
  const dds::Pacer pacer(scenario.cosim.pace, session);
  const std::unique_ptr<dds::StepTimes> step_times = dds::StepTimes::from_environment();  // bench only

  session.start();
  const std::int64_t last = scenario.cosim.steps;
  std::int64_t k = 0;
  std::optional<model::VehicleState> motion;  // of step k, once taken
  // The motion of step k + 1, taken while the correction computer works on step k (one
  // take less between the torques and the next measurement); a bad sample of it fails
  // step k + 1, as if it had been taken then.
  std::optional<model::VehicleState> motion_ahead;
  std::exception_ptr motion_ahead_error;
  std::optional<model::Measurement> measured;  // step k's, once published
  auto step = [&]() {
    if (!measured) {
      if (!motion) {
        if (motion_ahead_error) std::rethrow_exception(motion_ahead_error);
        std::optional<msg::Vehicle> sample = vehicle.try_take(k);
        if (!sample) {
          records.send();
          return dds::StepLoop::waiting_for_input();
        }
        motion = dds::from_msg(*sample);
      }
      // At most kPlantLead steps ahead of the logger (the window); then the pace.
      if (!session.window_open(k)) {
        records.send();
        return dds::StepLoop::blocked_on_window();
      }
      if (const auto due = pacer.due(k); Clock::now() < due) {
        records.send();
        return dds::StepLoop::blocked_until(due);
      }
      measured = model::measure(plant->state(), motion->course);
      msg::Measurement m = dds::to_msg(*measured);
      measurements.write(m, k);  // first: it is on the critical path
      if (records.full()) records.send();
      if (k < last) {
        try {
          if (std::optional<msg::Vehicle> next = vehicle.try_take(k + 1)) motion_ahead = dds::from_msg(*next);
        } catch (const std::runtime_error&) {
          motion_ahead_error = std::current_exception();
        }
      }
    }
    std::optional<msg::Torques> sample = torques.try_take(k);
    if (!sample) return dds::StepLoop::waiting_for_input();
    const model::Torques held = dds::from_msg(*sample);
    records.add(dds::to_msg(dds::StepRecord{*motion, plant->state(), *measured, held}), k);
    if (k < last) {
      if (step_times) step_times->mark();
      plant->advance(*motion, held, scenario.cosim.dt);
    } else {
      records.send();
    }
    session.step_done(k);
    motion = motion_ahead;
    motion_ahead.reset();
    measured.reset();
    ++k;
    return dds::StepLoop::stepped();
  };
  loop.watch(vehicle);
  loop.watch(torques);
  try {
    loop.run(step, [&] { return k > last; }, [&] { records.send(); });
  } catch (...) {
    // Whatever stops the run (a singular state, a bad sample, a peer's failure), the
    // logger gets the records up to the last step the plant had its torques for. The
    // loop has stopped: no other thread uses the batch now.
    try {
      records.send();
    } catch (const std::exception& e) {
      std::cerr << "gyro-plant: could not send the last records: " << e.what() << "\n";
    }
    throw;
  }
  if (step_times) step_times->close();
  session.finish(last);
}

}  // namespace
}  // namespace gyrocosim

int main(int argc, char** argv) {
  return gyrocosim::dds::service_main(argc, argv, gyrocosim::msg::ROLE_PLANT, "gyro-plant",
                                         gyrocosim::run);
}
