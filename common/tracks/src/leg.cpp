#include "gyrocosim/tracks/leg.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

namespace gyrocosim::tracks {

namespace {

using cplx = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

// f(x) = int_0^1 e^{ixu} du and g(x) = int_0^1 u e^{ixu} du. Below |x| = 1 the closed forms
// lose digits to cancellation (g's by 1/x^2), so the series, whose 22 terms leave < 1e-21.
void f_and_g(double x, cplx& f, cplx& g) {
  const cplx ix(0.0, x);
  if (std::fabs(x) < 1.0) {
    cplx term(1.0, 0.0);  // (ix)^n / n!
    f = g = cplx(0.0, 0.0);
    for (int n = 0; n < 22; ++n) {
      f += term / static_cast<double>(n + 1);
      g += term / static_cast<double>(n + 2);
      term *= ix / static_cast<double>(n + 1);
    }
    return;
  }
  const cplx e = std::exp(ix);
  f = (e - 1.0) / ix;
  g = e / ix + (e - 1.0) / (x * x);
}

// 8-point Gauss-Legendre nodes and weights on [-1, 1] (exact for polynomials of degree 15).
constexpr double kNodes[4] = {0.18343464249564980, 0.52553240991632899, 0.79666647741362674, 0.96028985649753623};
constexpr double kWeights[4] = {0.36268378337836198, 0.31370664587788729, 0.22238103445337447, 0.10122853629037626};

}  // namespace

double normalized_course(double course) {
  const double c = std::fmod(course, kTwoPi);
  return c < 0.0 ? c + kTwoPi : c;
}

double leg_latitude(const LegKinematics& leg, double radius, double t) {
  cplx f, g;
  f_and_g(leg.turn_rate * t, f, g);
  const cplx north_east = std::polar(1.0, leg.course0) * (leg.speed0 * t * f + leg.acceleration * t * t * g);
  return leg.lat0 + north_east.real() / radius;
}

double leg_max_abs_latitude(const LegKinematics& leg, double radius, double duration) {
  double worst = std::max(std::fabs(leg.lat0), std::fabs(leg_latitude(leg, radius, duration)));
  const double w = leg.turn_rate;
  if (w == 0.0) return worst;  // phi is monotone on a straight leg
  // The times where psi0 + w t = pi/2 + k pi, k running over the half turns inside the leg.
  const double end = leg.course0 + w * duration;
  const double lo = std::min(leg.course0, end), hi = std::max(leg.course0, end);
  for (double k = std::ceil((lo - kPi / 2) / kPi); kPi / 2 + k * kPi <= hi; k += 1.0) {
    const double t = (kPi / 2 + k * kPi - leg.course0) / w;
    if (t > 0.0 && t < duration) worst = std::max(worst, std::fabs(leg_latitude(leg, radius, t)));
  }
  return worst;
}

LegMotion::LegMotion(const LegKinematics& leg, double lon0, double duration, const model::EarthParams& earth)
    : leg_(leg), lon0_(lon0), radius_(earth.radius) {
  if (leg.turn_rate == 0.0) return;
  // Panels: at most 0.25 rad of turn, and a latitude change of at most 5 % of cos(phi) (the
  // integrand's sec(phi) steepens towards the pole). Gauss-Legendre's error on such a panel
  // is of order 0.25^16 / 16! relative: rounding is what is left.
  const double v_max = std::max(leg.speed0, leg.speed0 + leg.acceleration * duration);
  const double cos_min = std::cos(leg_max_abs_latitude(leg, radius_, duration));
  const double n = std::ceil(std::max({std::fabs(leg.turn_rate) * duration / 0.25,
                                       v_max * duration / (0.05 * radius_ * cos_min), 1.0}));
  panel_ = duration / n;
  lon_at_.reserve(static_cast<std::size_t>(n));
  double lon = lon0_;
  for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
    lon_at_.push_back(lon);
    lon += quadrature(static_cast<double>(j) * panel_, static_cast<double>(j + 1) * panel_);
  }
}

double LegMotion::lon_rate(double t) const {
  const double v = leg_.speed0 + leg_.acceleration * t;
  return v * std::sin(leg_.course0 + leg_.turn_rate * t) / (radius_ * std::cos(leg_latitude(leg_, radius_, t)));
}

double LegMotion::quadrature(double a, double b) const {
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    sum += kWeights[i] * (lon_rate(mid - half * kNodes[i]) + lon_rate(mid + half * kNodes[i]));
  }
  return half * sum;
}

model::VehicleState LegMotion::at(double t) const {
  model::VehicleState s;
  s.lat = leg_latitude(leg_, radius_, t);
  // The leg's validation keeps v >= 0 at both ends; only rounding could take it below.
  s.speed = std::max(0.0, leg_.speed0 + leg_.acceleration * t);
  const double course = leg_.course0 + leg_.turn_rate * t;
  s.course = normalized_course(course);
  s.vn = s.speed * std::cos(course);
  s.ve = s.speed * std::sin(course);
  if (leg_.turn_rate != 0.0) {
    const auto j = std::min(lon_at_.size() - 1, static_cast<std::size_t>(t / panel_));
    s.lon = lon_at_[j] + quadrature(static_cast<double>(j) * panel_, t);
    return s;
  }
  // Straight: d lon / d phi = tan(psi) sec(phi) integrates to atanh(sin phi); where the change
  // of latitude is tiny that difference cancels and the midpoint rule (error O(dphi^3)) is exact
  // to rounding.
  const double dlat = s.lat - leg_.lat0;
  if (std::fabs(dlat) < 1e-6) {
    const double distance = leg_.speed0 * t + 0.5 * leg_.acceleration * t * t;
    s.lon = lon0_ + distance * std::sin(leg_.course0) / (radius_ * std::cos(leg_.lat0 + 0.5 * dlat));
  } else {
    s.lon = lon0_ + std::tan(leg_.course0) * (std::atanh(std::sin(s.lat)) - std::atanh(std::sin(leg_.lat0)));
  }
  return s;
}

}  // namespace gyrocosim::tracks
