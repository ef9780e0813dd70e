#include "gyrocosim/model/gyrosphere.hpp"

#include <cmath>
#include <sstream>

#include "gyrocosim/model/earth.hpp"

namespace gyrocosim::model {
namespace {

// Built only on the error path, so the hot path stays free of allocation.
[[noreturn]] void throw_singular(const char* quantity, double value, const char* guard_name,
                                 double guard) {
  std::ostringstream msg;
  msg.precision(17);
  msg << "gyrosphere singular: " << quantity << " = " << value << " is below the guard ";
  msg.precision(6);
  msg << guard_name << " = " << guard << "; (1.1) cannot be solved for the rates";
  throw SingularityError(msg.str());
}

[[noreturn]] void throw_non_finite(const char* what, double value) {
  std::ostringstream msg;
  msg << "gyrosphere: " << what << " = " << value << " is not finite";
  throw SingularityError(msg.str());
}

void require_finite(const char* what, double value) {
  if (!std::isfinite(value)) throw_non_finite(what, value);
}

void require_finite_inputs(const GyroAngles& x, double lat, double vn, double ve, const Torques& m) {
  require_finite("alpha", x.alpha);
  require_finite("beta", x.beta);
  require_finite("gamma", x.gamma);
  require_finite("delta", x.delta);
  require_finite("lat", lat);
  require_finite("v_N", vn);
  require_finite("v_E", ve);
  require_finite("M_zeta", m.m_zeta);
  require_finite("M_x*", m.m_xstar);
  require_finite("M_z", m.m_z);
  require_finite("M_y1", m.m_y1);
}

void require_finite_rates(const GyroRates& r) {
  require_finite("alpha'", r.alpha);
  require_finite("beta'", r.beta);
  require_finite("gamma'", r.gamma);
  require_finite("delta'", r.delta);
}

// Returns cos(beta) after checking both shared guards.
double guarded_cos_beta(double beta, double cos_lat, const SingularityGuard& guard) {
  const double cos_beta = std::cos(beta);
  if (!(std::fabs(cos_beta) >= guard.min_cos_beta)) {
    throw_singular("|cos(beta)|", std::fabs(cos_beta), "min_cos_beta", guard.min_cos_beta);
  }
  if (!(cos_lat >= guard.min_cos_lat)) {
    throw_singular("cos(lat)", cos_lat, "min_cos_lat", guard.min_cos_lat);
  }
  return cos_beta;
}

}  // namespace

GyroRates two_rotor_rates(const GyroParams& gyro, const EarthParams& earth, const GyroAngles& x,
                          double lat, double vn, double ve, const Torques& m,
                          const SingularityGuard& guard) {
  require_finite_inputs(x, lat, vn, ve, m);
  const double sin_lat = std::sin(lat), cos_lat = std::cos(lat);
  const double cb = guarded_cos_beta(x.beta, cos_lat, guard);
  const double sb = std::sin(x.beta);
  const double half_angle = gyro.epsilon - x.delta;
  const double sin_ed = std::sin(half_angle);
  const double cos_ed = std::cos(half_angle);
  if (!(std::fabs(sin_ed) >= guard.min_sin_eps_minus_delta)) {
    throw_singular("|sin(eps - delta)|", std::fabs(sin_ed), "min_sin_eps_minus_delta",
                   guard.min_sin_eps_minus_delta);
  }
  if (!(std::fabs(cos_ed) >= guard.min_cos_eps_minus_delta)) {
    throw_singular("|cos(eps - delta)|", std::fabs(cos_ed), "min_cos_eps_minus_delta",
                   guard.min_cos_eps_minus_delta);
  }
  const double h_star = 2.0 * gyro.B * cos_ed;
  const double xi_star = 2.0 * gyro.B * sin_ed;
  const FrameRates u = frame_rates(earth, sin_lat, cos_lat, std::tan(lat), vn, ve);
  const double ca = std::cos(x.alpha);
  const double sa = std::sin(x.alpha);

  GyroRates r;
  // [H*]' = Xi* delta' = M_z.
  r.delta = m.m_z / xi_star;
  // [H* sin beta]' = M_z sin beta + H* cos beta beta' in the first equation.
  r.beta = (m.m_zeta - m.m_z * sb - h_star * (u.u1 * ca * cb + u.u2 * sa * cb)) / (h_star * cb);
  // Second equation divided by H* cos beta.
  r.alpha = (m.m_xstar / h_star - u.u1 * sa * sb + u.u2 * ca * sb - u.u3 * cb) / cb;
  // Fourth equation divided by Xi*.
  r.gamma = (gyro.kappa * std::sin(x.delta) * std::cos(x.delta) - m.m_y1) / xi_star -
            r.alpha * sb + u.u1 * sa * cb - u.u2 * ca * cb - u.u3 * sb;
  require_finite_rates(r);
  return r;
}

GyroRates single_rotor_rates(const GyroParams& gyro, const EarthParams& earth, const GyroAngles& x,
                             double lat, double vn, double ve, const Torques& m,
                             const SingularityGuard& guard) {
  require_finite_inputs(x, lat, vn, ve, m);
  const double sin_lat = std::sin(lat), cos_lat = std::cos(lat);
  const double cb = guarded_cos_beta(x.beta, cos_lat, guard);
  const double sb = std::sin(x.beta);
  // Section 3: eps = 0, so H* = H = 2B and [H*]' = 0; gyro.epsilon, gamma, delta, M_z and
  // M_y1 take no part.
  const double h = 2.0 * gyro.B;
  if (!(h > 0.0)) throw_singular("H = 2B", h, "0", 0.0);
  const FrameRates u = frame_rates(earth, sin_lat, cos_lat, std::tan(lat), vn, ve);
  const double ca = std::cos(x.alpha);
  const double sa = std::sin(x.alpha);

  GyroRates r;
  r.beta = (m.m_zeta - h * (u.u1 * ca * cb + u.u2 * sa * cb)) / (h * cb);
  r.alpha = (m.m_xstar / h - u.u1 * sa * sb + u.u2 * ca * sb - u.u3 * cb) / cb;
  require_finite_rates(r);
  return r;
}

Measurement measure(const GyroAngles& x, double course) {
  return Measurement{x.beta, x.gamma, course + x.alpha};
}

}  // namespace gyrocosim::model
