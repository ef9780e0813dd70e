#pragma once
// The correction law (1.2)-(1.3) as a pure function.
#include "gyrocosim/model/types.hpp"

namespace gyrocosim::laws {

struct RoitenbergConstants {
  double H = 0.0;    // 2B cos eps, the rest value
  double Xi = 0.0;   // 2B sin eps, the rest value
  model::LawGains gains;
  model::EarthParams earth;
};

RoitenbergConstants roitenberg_constants(const model::GyroParams& gyro, const model::LawGains& gains,
                                         const model::EarthParams& earth);

// (1.2)-(1.3) from the measured beta, gamma, psi+alpha, the speed v and the latitude phi.
model::Torques roitenberg1965(const RoitenbergConstants& c, const model::Measurement& m, double v,
                              double phi);

}  // namespace gyrocosim::laws
