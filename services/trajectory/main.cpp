// gyro-trajectory: the vehicle's true motion and what its instruments report, for every
// step, in batches of up to 32 steps (topics vehicle and instruments). It needs no input,
// so it runs ahead of the loop, at most kTrajectoryLead steps ahead of the logger (the window), and so
// is never on the critical path.
#include "gyrocosim/dds/endpoints.hpp"
#include "gyrocosim/dds/service.hpp"
#include "gyrocosim/trajectory/trajectory.hpp"

namespace gyrocosim {
namespace {

void run(dds::ServiceContext& context) {
  const config::Scenario& scenario = context.scenario;
  dds::Session& session = context.session;
  const trajectory::Trajectory path(scenario);
  dds::BatchWriter<msg::VehicleBatch> vehicle(session, msg::ROLE_PLANT);
  dds::BatchWriter<msg::InstrumentsBatch> instruments(session, msg::ROLE_CORRECTION);
  // Both batches go out when full, at the end, and before this service waits: the steps
  // it holds may be the ones the loop needs next.
  auto send = [&](std::int64_t through) {
    vehicle.send();
    instruments.send();
    session.step_done(through);
  };

  session.start();
  const std::int64_t last = scenario.cosim.steps;
  for (std::int64_t k = 0; k <= last; ++k) {
    if (!session.window_open(k)) {
      if (!vehicle.empty()) send(k - 1);
      session.wait_for_window(k);
    }
    const model::VehicleState truth = path.at(k);
    vehicle.add(dds::to_msg(truth), k);
    instruments.add(dds::to_msg(path.instruments(k, truth, scenario.vehicle.instruments)), k);
    if (vehicle.full() || k == last) send(k);
  }
  session.finish(last);
}

}  // namespace
}  // namespace gyrocosim

int main(int argc, char** argv) {
  return gyrocosim::dds::service_main(argc, argv, gyrocosim::msg::ROLE_TRAJECTORY, "gyro-trajectory",
                                         gyrocosim::run);
}
