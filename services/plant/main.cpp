// gyro-plant: the gyrosphere on its stabilised platform. At step k it publishes what the
// platform measures (the correction computer's input), waits for the torques computed
// from that measurement, and integrates (1.1) over [t_k, t_k + dt) with them held, using
// the true motion of step k. Step k's record (motion, true state, measurement, torques:
// the logger's one sample per step) goes out after the measurement of step k + 1, off the
// closed loop's path, or before the plant waits for anything but the torques, at the end
// and when the integration fails. It also keeps the pace (cosim.pace) and stays at most
// kPlantLead steps ahead of the logger. The step runs where its last input lands
// (dds::StepLoop): usually the torques.
#include <chrono>
#include <functional>
#include <optional>

#include "gyrocosim/dds/endpoints.hpp"
#include "gyrocosim/dds/service.hpp"
#include "gyrocosim/dds/step_loop.hpp"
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
  dds::Reader<msg::Vehicle> vehicle(session);
  dds::Reader<msg::Torques> torques(session);
  dds::Writer<msg::Measurement> measurements(session, 1);  // correction
  dds::Writer<msg::Record> records(session, 1);            // logger
  const dds::Pacer pacer(scenario.cosim.pace, session);

  session.start();
  const std::int64_t last = scenario.cosim.steps;
  std::int64_t k = 0;
  std::optional<model::VehicleState> motion;  // of step k, once taken
  std::optional<model::Measurement> measured;  // step k's, once published
  std::optional<dds::StepRecord> record;       // of step record_step, not yet sent
  std::int64_t record_step = -1;
  auto send_record = [&]() {
    if (!record) return;
    msg::Record r = dds::to_msg(*record);
    record.reset();  // first: a failed write is not tried again on the way out
    records.write(r, record_step);
  };
  auto step = [&]() {
    if (!measured) {
      if (!motion) {
        std::optional<msg::Vehicle> sample = vehicle.try_take(k);
        if (!sample) {
          send_record();
          return dds::StepLoop::waiting_for_input();
        }
        motion = dds::from_msg(*sample);
      }
      // At most kPlantLead steps ahead of the logger; then the pace.
      if (session.logger_step() < k - dds::kPlantLead) {
        send_record();
        return dds::StepLoop::blocked_until(Clock::now() + std::chrono::milliseconds(1));
      }
      if (const auto due = pacer.due(k); Clock::now() < due) {
        send_record();
        return dds::StepLoop::blocked_until(due);
      }
      measured = model::measure(plant->state(), motion->course);
      msg::Measurement m = dds::to_msg(*measured);
      measurements.write(m, k);  // first: it is on the critical path
      send_record();
    }
    std::optional<msg::Torques> sample = torques.try_take(k);
    if (!sample) return dds::StepLoop::waiting_for_input();
    const model::Torques held = dds::from_msg(*sample);
    record = dds::StepRecord{*motion, plant->state(), *measured, held};
    record_step = k;
    if (k < last) {
      plant->advance(*motion, held, scenario.cosim.dt);
    } else {
      send_record();
    }
    session.step_done(k);
    motion.reset();
    measured.reset();
    ++k;
    return dds::StepLoop::stepped();
  };
  // Whatever stops the run (a singular state, a bad sample), the logger gets the record
  // of the last step the plant had its torques for.
  std::function<dds::StepLoop::Progress()> try_step = [&]() {
    try {
      return step();
    } catch (...) {
      send_record();
      throw;
    }
  };
  loop.watch(vehicle);
  loop.watch(torques);
  loop.run(try_step, [&] { return k > last; });
  session.finish(last);
}

}  // namespace
}  // namespace gyrocosim

int main(int argc, char** argv) {
  return gyrocosim::dds::service_main(argc, argv, gyrocosim::msg::ROLE_PLANT, "gyro-plant",
                                         gyrocosim::run);
}
