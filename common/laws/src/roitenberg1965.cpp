#include "gyrocosim/laws/roitenberg1965.hpp"

#include <cmath>

namespace gyrocosim::laws {

RoitenbergConstants roitenberg_constants(const model::GyroParams& gyro, const model::LawGains& gains,
                                         const model::EarthParams& earth) {
  return RoitenbergConstants{gyro.H(), gyro.Xi(), gains, earth};
}

// The law (1.2)-(1.3) stands in three places on purpose: here, in the C plugin
// (deploy/plugins/example-law) and in the standalone correction computer
// (services/standalone-correction); the tests require all three to give the same files,
// bit for bit (same operations in the same order): change them together.
model::Torques roitenberg1965(const RoitenbergConstants& c, const model::Measurement& m, double v,
                              double phi) {
  const double k = c.gains.K;
  const double v_r = v / c.earth.radius;
  const double cb = std::cos(m.beta);
  const double sb = std::sin(m.beta);
  const double sg = std::sin(m.gamma);
  const double cos_pa = std::cos(m.psi_plus_alpha);
  const double sin_pa = std::sin(m.psi_plus_alpha);
  const double tan_phi = std::tan(phi);
  const double u_cos = c.earth.rotation_rate * std::cos(phi);
  const double u_sin = c.earth.rotation_rate * std::sin(phi);
  // The vertical rate of the frame as the computer sees it: U sin(phi) + (v/R) sin(psi+alpha) tan(phi).
  const double vertical = u_sin + v_r * sin_pa * tan_phi;

  model::Torques t;
  // (1.2)
  t.m_zeta = -c.H * v_r * cos_pa * cb - c.gains.mu * k * sb;
  t.m_z = -k * sg;
  t.m_xstar = -c.H * v_r * sin_pa * sb + c.H * vertical * cb + k * sb;
  // (1.3)
  t.m_y1 = -c.Xi * (u_cos + v_r * sin_pa) * cb - c.Xi * vertical * sb + c.gains.sigma * k * sg;
  return t;
}

}  // namespace gyrocosim::laws
