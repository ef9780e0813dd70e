#pragma once
// A manoeuvring leg: over [0, T] the speed and the course change linearly,
//   v(t) = v0 + a t,   psi(t) = psi0 + w t,
// and the position follows MODEL.md's kinematics phi' = v_N / R, lon' = v_E / (R cos phi)
// with v_N = v cos psi, v_E = v sin psi. The latitude has a closed form (below); the
// longitude too when w = 0 (d lon / d phi = tan(psi) sec(phi)); a turning leg's longitude is
// a Gauss-Legendre quadrature of lon' along the closed-form latitude, on panels small enough
// that its error is far below 1e-9 of the distance (manoeuvre_test checks it against an
// independent integration).
#include <vector>

#include "gyrocosim/model/types.hpp"

namespace gyrocosim::tracks {

struct LegKinematics {
  double lat0 = 0.0;           // [rad] at the leg's start
  double speed0 = 0.0;         // [m/s] at the leg's start
  double course0 = 0.0;        // [rad] at the leg's start, from north, clockwise (any real value)
  double acceleration = 0.0;   // a [m/s^2]
  double turn_rate = 0.0;      // w [rad/s], positive turns clockwise (to starboard)
};

// The latitude t seconds into the leg, in closed form:
//   phi(t) = phi0 + Re( e^{i psi0} (v0 t f(w t) + a t^2 g(w t)) ) / R,
//   f(x) = integral_0^1 e^{ixu} du,  g(x) = integral_0^1 u e^{ixu} du
// (a series for small |x|, where the closed forms of f and g cancel).
double leg_latitude(const LegKinematics& leg, double radius, double t);

// The largest |phi| over [0, T], exactly: phi' = v cos(psi) / R changes sign only where
// cos(psi(t)) = 0 (v >= 0 over a valid leg), so the extremes lie there or at the ends.
double leg_max_abs_latitude(const LegKinematics& leg, double radius, double duration);

// The motion of one leg from its start position, t in [0, T].
class LegMotion {
 public:
  LegMotion(const LegKinematics& leg, double lon0, double duration, const model::EarthParams& earth);
  model::VehicleState at(double t) const;

 private:
  double lon_rate(double t) const;           // lon' = v_E / (R cos phi)
  double quadrature(double a, double b) const;  // 8-point Gauss-Legendre of lon_rate over [a, b]
  LegKinematics leg_;
  double lon0_ = 0.0;
  double radius_ = 0.0;
  double panel_ = 0.0;            // turning legs: the panel width [s]
  std::vector<double> lon_at_;    // turning legs: lon at each panel's start
};

// psi in [0, 2 pi).
double normalized_course(double course);

}  // namespace gyrocosim::tracks
