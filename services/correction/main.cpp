// gyro-correction: the correction computer. At step k it takes the instruments' v and
// phi and the platform's measurement, computes the torques (1.2)-(1.3) with the law the
// scenario selects, and publishes them; the plant holds them over [t_k, t_k + dt).
#include "gyrocosim/dds/endpoints.hpp"
#include "gyrocosim/dds/service.hpp"
#include "gyrocosim/laws/correction_law.hpp"
#include "gyrocosim/model/time.hpp"

namespace gyrocosim {
namespace {

void run(dds::ServiceContext& context) {
  const config::Scenario& scenario = context.scenario;
  dds::Session& session = context.session;
  auto law = laws::make_law(scenario);
  dds::Reader<msg::Instruments> instruments(session);
  dds::Reader<msg::Measurement> measurements(session);
  dds::Writer<msg::Torques> torques(session, 2);  // plant, logger

  session.start();
  const std::int64_t last = scenario.cosim.steps;
  for (std::int64_t k = 0; k <= last; ++k) {
    const model::Instruments seen = dds::from_msg(instruments.take(k));
    const model::Measurement measured = dds::from_msg(measurements.take(k));
    const double t = model::step_time_s(k, scenario.cosim.dt_ns);
    const model::Torques out = law->torques(measured, seen, t);
    laws::check_finite(out, law->name(), t);
    msg::Torques sample = dds::to_msg(out);
    torques.write(sample, k);
    session.step_done(k);
  }
  session.finish(last);
}

}  // namespace
}  // namespace gyrocosim

int main(int argc, char** argv) {
  return gyrocosim::dds::service_main(argc, argv, gyrocosim::msg::ROLE_CORRECTION, "gyro-correction",
                                         gyrocosim::run);
}
