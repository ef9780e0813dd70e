// gyro-correction: the correction computer. At step k it takes the instruments' v and
// phi and the platform's measurement, computes the torques (1.2)-(1.3) with the law the
// scenario selects, and publishes them; the plant holds them over [t_k, t_k + dt). The
// step runs where its last input lands (dds::StepLoop).
#include <optional>

#include "gyrocosim/dds/endpoints.hpp"
#include "gyrocosim/dds/service.hpp"
#include "gyrocosim/dds/step_loop.hpp"
#include "gyrocosim/laws/correction_law.hpp"
#include "gyrocosim/model/time.hpp"

namespace gyrocosim {
namespace {

void run(dds::ServiceContext& context) {
  const config::Scenario& scenario = context.scenario;
  dds::Session& session = context.session;
  auto law = laws::make_law(scenario);
  dds::StepLoop loop(session);  // before the endpoints: outlives them
  dds::BatchReader<msg::InstrumentsBatch> instruments(session);
  dds::Reader<msg::Measurement> measurements(session);
  dds::Writer<msg::Torques> torques(session, msg::ROLE_PLANT);

  session.start();
  const std::int64_t last = scenario.cosim.steps;
  std::int64_t k = 0;
  std::optional<model::Instruments> seen;  // of step k, once taken
  // Step k as soon as both its inputs are there (the measurement is the last, usually).
  auto try_step = [&]() {
    if (!seen) {
      std::optional<msg::Instruments> sample = instruments.try_take(k);
      if (!sample) return dds::StepLoop::waiting_for_input();
      seen = dds::from_msg(*sample);
    }
    std::optional<msg::Measurement> sample = measurements.try_take(k);
    if (!sample) return dds::StepLoop::waiting_for_input();
    const model::Measurement measured = dds::from_msg(*sample);
    const double t = model::step_time_s(k, scenario.cosim.dt_ns);
    const model::Torques out = law->torques(measured, *seen, t);
    laws::check_finite(out, law->name(), t);
    msg::Torques reply = dds::to_msg(out);
    torques.write(reply, k);
    session.step_done(k);
    seen.reset();
    ++k;
    return dds::StepLoop::stepped();
  };
  loop.watch(instruments);
  loop.watch(measurements);
  loop.run(try_step, [&] { return k > last; });
  session.finish(last);
}

}  // namespace
}  // namespace gyrocosim

int main(int argc, char** argv) {
  return gyrocosim::dds::service_main(argc, argv, gyrocosim::msg::ROLE_CORRECTION, "gyro-correction",
                                         gyrocosim::run);
}
