// gyro-plant: the gyrosphere on its stabilised platform. At step k it publishes what the
// platform measures (the correction computer's input) and the true state (for the
// record), waits for the torques computed from that measurement, and integrates (1.1)
// over [t_k, t_k + dt) with them held, using the true motion of step k. It also keeps
// the pace (cosim.pace) and stays at most kPlantLead steps ahead of the logger. The step
// runs where its last input lands (dds::StepLoop): usually the torques.
#include <chrono>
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
  dds::Writer<msg::Measurement> measurements(session, 2);  // correction, logger
  dds::Writer<msg::Truth> truth(session, 1);               // logger
  const dds::Pacer pacer(scenario.cosim.pace, session);

  session.start();
  const std::int64_t last = scenario.cosim.steps;
  std::int64_t k = 0;
  std::optional<model::VehicleState> motion;  // of step k, once taken
  bool published = false;                     // step k's measurement and truth
  auto try_step = [&]() {
    if (!published) {
      if (!motion) {
        std::optional<msg::Vehicle> sample = vehicle.try_take(k);
        if (!sample) return dds::StepLoop::waiting_for_input();
        motion = dds::from_msg(*sample);
      }
      // At most kPlantLead steps ahead of the logger; then the pace.
      if (session.logger_step() < k - dds::kPlantLead) {
        return dds::StepLoop::blocked_until(Clock::now() + std::chrono::milliseconds(1));
      }
      if (const auto due = pacer.due(k); Clock::now() < due) return dds::StepLoop::blocked_until(due);
      const model::GyroAngles x = plant->state();
      msg::Measurement m = dds::to_msg(model::measure(x, motion->course));
      measurements.write(m, k);  // first: it is on the critical path
      msg::Truth t = dds::to_msg(x);
      truth.write(t, k);
      published = true;
    }
    std::optional<msg::Torques> sample = torques.try_take(k);
    if (!sample) return dds::StepLoop::waiting_for_input();
    const model::Torques held = dds::from_msg(*sample);
    if (k < last) plant->advance(*motion, held, scenario.cosim.dt);
    session.step_done(k);
    motion.reset();
    published = false;
    ++k;
    return dds::StepLoop::stepped();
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
