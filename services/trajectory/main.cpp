// gyro-trajectory: the vehicle's true motion and what its instruments report, one sample
// of each per step. It needs no input, so it runs ahead of the loop, at most
// kTrajectoryLead steps ahead of the logger, and so is never on the critical path.
#include "gyrocosim/dds/endpoints.hpp"
#include "gyrocosim/dds/service.hpp"
#include "gyrocosim/trajectory/trajectory.hpp"

namespace gyrocosim {
namespace {

void run(dds::ServiceContext& context) {
  const config::Scenario& scenario = context.scenario;
  dds::Session& session = context.session;
  const trajectory::Trajectory path(scenario);
  dds::Writer<msg::Vehicle> vehicle(session, 1);          // plant
  dds::Writer<msg::Instruments> instruments(session, 1);  // correction

  session.start();
  const std::int64_t last = scenario.cosim.steps;
  for (std::int64_t k = 0; k <= last; ++k) {
    session.wait_for_logger(k - dds::kTrajectoryLead);
    const model::VehicleState truth = path.at(k);
    msg::Vehicle v = dds::to_msg(truth);
    vehicle.write(v, k);
    msg::Instruments i = dds::to_msg(trajectory::instruments(truth, scenario.vehicle.instruments));
    instruments.write(i, k);
    session.step_done(k);
  }
  session.finish(last);
}

}  // namespace
}  // namespace gyrocosim

int main(int argc, char** argv) {
  return gyrocosim::dds::service_main(argc, argv, gyrocosim::msg::ROLE_TRAJECTORY, "gyro-trajectory",
                                         gyrocosim::run);
}
