// gyro-plant: the gyrosphere on its stabilised platform. At step k it publishes what the
// platform measures (the correction computer's input) and the true state (for the
// record), waits for the torques computed from that measurement, and integrates (1.1)
// over [t_k, t_k + dt) with them held, using the true motion of step k. It also keeps
// the pace (cosim.pace) and stays at most kPlantLead steps ahead of the logger.
#include "gyrocosim/dds/endpoints.hpp"
#include "gyrocosim/dds/service.hpp"
#include "gyrocosim/model/gyrosphere.hpp"
#include "gyrocosim/model/plant.hpp"

namespace gyrocosim {
namespace {

void run(dds::ServiceContext& context) {
  const config::Scenario& scenario = context.scenario;
  dds::Session& session = context.session;
  const config::GyrosphereConfig& gyro = scenario.gyrosphere;
  auto plant = model::make_plant(gyro.model, gyro.params, scenario.earth, gyro.initial, gyro.solver);
  dds::Reader<msg::Vehicle> vehicle(session);
  dds::Reader<msg::Torques> torques(session);
  dds::Writer<msg::Measurement> measurements(session, 2);  // correction, logger
  dds::Writer<msg::Truth> truth(session, 1);               // logger
  dds::Pacer pacer(scenario.cosim.pace, session);

  session.start();
  const std::int64_t last = scenario.cosim.steps;
  for (std::int64_t k = 0; k <= last; ++k) {
    const model::VehicleState motion = dds::from_msg(vehicle.take(k));
    session.wait_for_logger(k - dds::kPlantLead);
    pacer.wait_for_step(k);
    const model::GyroAngles x = plant->state();
    msg::Measurement m = dds::to_msg(model::measure(x, motion.course));
    measurements.write(m, k);  // first: it is on the critical path
    msg::Truth t = dds::to_msg(x);
    truth.write(t, k);
    const model::Torques held = dds::from_msg(torques.take(k));
    if (k < last) plant->advance(motion, held, scenario.cosim.dt);
    session.step_done(k);
  }
  session.finish(last);
}

}  // namespace
}  // namespace gyrocosim

int main(int argc, char** argv) {
  return gyrocosim::dds::service_main(argc, argv, gyrocosim::msg::ROLE_PLANT, "gyro-plant",
                                         gyrocosim::run);
}
