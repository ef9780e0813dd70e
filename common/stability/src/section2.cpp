#include "gyrocosim/stability/section2.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "gyrocosim/config/error.hpp"

namespace gyrocosim::stability {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string number(double x) {
  std::ostringstream out;
  out.precision(10);
  out << x;
  return out.str();
}

[[noreturn]] void reject(const std::string& key, double value, const std::string& rule) {
  throw config::ConfigError(key + " = " + number(value) + ": " + rule);
}

void require_positive(const std::string& key, double value) {
  if (!(std::isfinite(value) && value > 0.0)) reject(key, value, "must be a finite number > 0");
}

void require_finite(const std::string& key, double value) {
  if (!std::isfinite(value)) reject(key, value, "must be a finite number");
}

}  // namespace

double s_lower_bound_26(double H, const model::LawGains& gains) {
  return gains.mu * gains.mu * gains.K / (4.0 * H);
}

double kappa_lower_bound_27(const model::LawGains& gains) {
  return gains.sigma * gains.sigma * gains.K / 4.0;
}

Section2::Section2(const model::GyroParams& gyro, const model::LawGains& gains,
                   const model::EarthParams& earth, double s, model::GyroModel kind)
    : gyro_(gyro), gains_(gains), earth_(earth), s_(s), single_rotor_(kind == model::GyroModel::single_rotor) {
  require_positive("gyrosphere.B", gyro.B);
  require_positive("correction.K", gains.K);
  require_finite("correction.mu", gains.mu);
  require_finite("earth.radius", earth.radius);
  require_positive("earth.radius", earth.radius);
  require_finite("earth.rotation_rate", earth.rotation_rate);
  require_finite("stability.s", s);
  if (single_rotor_) {
    // Section 3: eps = 0, one rotor of angular momentum H = 2B.
    H_ = 2.0 * gyro.B;
    Xi_ = 0.0;
  } else {
    require_finite("gyrosphere.epsilon_deg", gyro.epsilon * 180.0 / kPi);
    if (!(gyro.epsilon > 0.0 && gyro.epsilon < kPi / 2.0)) {
      reject("gyrosphere.epsilon_deg", gyro.epsilon * 180.0 / kPi,
             "the two-rotor analysis needs 0 < epsilon < 90 deg (H = 2B cos eps > 0, Xi = 2B sin eps > 0)");
    }
    require_finite("correction.sigma", gains.sigma);
    require_finite("gyrosphere.kappa", gyro.kappa);
    H_ = gyro.H();
    Xi_ = gyro.Xi();
  }

  // (2.5), (2.6): the roots eps1 +- i omega1 of (2.4) are complex only for s > mu^2 K / (4H).
  const double s_bound = s_lower_bound_26(H_, gains);
  if (!(s > s_bound)) {
    reject("stability.s", s,
           "violates (2.6): s must exceed mu^2 K / (4H) = " + number(s_bound) + " (mu = " + number(gains.mu) +
               ", K = " + number(gains.K) + ", H = " + number(H_) + ")");
  }
  eps1_ = -gains.mu * gains.K / (2.0 * H_);
  omega1_ = std::sqrt(s * gains.K / H_ - eps1_ * eps1_);
  if (!(omega1_ > 0.0)) {
    // s sits so close to the bound that omega1 rounds to 0: the transform (2.12) would divide by 0.
    reject("stability.s", s, "is too close to the (2.6) bound " + number(s_bound) + ": omega1 of (2.5) is 0");
  }

  if (!single_rotor_) {
    // (2.7), (2.10): the roots eps2 +- i omega2 of (2.9) are complex only for kappa > sigma^2 K / 4.
    const double kappa_bound = kappa_lower_bound_27(gains);
    if (!(gyro.kappa > kappa_bound)) {
      reject("gyrosphere.kappa", gyro.kappa,
             "violates (2.7): kappa must exceed sigma^2 K / 4 = " + number(kappa_bound) + " (sigma = " +
                 number(gains.sigma) + ", K = " + number(gains.K) + ")");
    }
    eps2_ = -gains.sigma * gains.K / (2.0 * Xi_);
    omega2_ = std::sqrt(gyro.kappa * gains.K / (Xi_ * Xi_) - eps2_ * eps2_);
    if (!(omega2_ > 0.0)) {
      reject("gyrosphere.kappa", gyro.kappa,
             "is too close to the (2.7) bound " + number(kappa_bound) + ": omega2 of (2.10) is 0");
    }
  }
}

Coefficients21 Section2::coefficients(double lat, double vn, double ve) const {
  const double U = earth_.rotation_rate;
  const double R = earth_.radius;
  Coefficients21 c;
  c.f1 = (vn / R) * std::tan(lat);
  c.f2 = U * std::cos(lat);
  if (!single_rotor_) {
    c.F1 = (Xi_ / H_) * (U * std::sin(lat) + (ve / R) * std::tan(lat));
    c.F2 = (Xi_ / H_) * (vn / R);
    c.F3 = (H_ / Xi_) * (U * std::cos(lat) + ve / R);
  }
  return c;
}

Eigen::Matrix4d Section2::transform_211() const {
  const double K = gains_.K;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  // alpha = x1, beta = (eps1 H/K) x1 + (omega1 H/K) x2
  T(0, 0) = 1.0;
  T(1, 0) = eps1_ * H_ / K;
  T(1, 1) = omega1_ * H_ / K;
  if (!single_rotor_) {
    // gamma = omega2 x3 + eps2 x4, delta = -(K/Xi) x4
    T(2, 2) = omega2_;
    T(2, 3) = eps2_;
    T(3, 3) = -K / Xi_;
  }
  return T;
}

Eigen::Matrix4d Section2::inverse_transform_212() const {
  const double K = gains_.K;
  Eigen::Matrix4d Ti = Eigen::Matrix4d::Identity();
  // x1 = alpha, x2 = -(eps1/omega1) alpha + (K/(omega1 H)) beta
  Ti(0, 0) = 1.0;
  Ti(1, 0) = -eps1_ / omega1_;
  Ti(1, 1) = K / (omega1_ * H_);
  if (!single_rotor_) {
    // x3 = gamma/omega2 + (eps2 Xi/(omega2 K)) delta, x4 = -(Xi/K) delta
    Ti(2, 2) = 1.0 / omega2_;
    Ti(2, 3) = eps2_ * Xi_ / (omega2_ * K);
    Ti(3, 3) = -Xi_ / K;
  }
  return Ti;
}

Eigen::Matrix4d Section2::system_matrix_22(double lat, double vn, double ve) const {
  const Coefficients21 c = coefficients(lat, vn, ve);
  const double K = gains_.K;
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  // alpha' - (K/H) beta = f1 alpha + f2 beta - F1 delta
  M(0, 0) = c.f1;
  M(0, 1) = K / H_ + c.f2;
  // beta' + (mu K/H) beta + s alpha = [s - f2] alpha + F2 delta
  M(1, 0) = -s_ + (s_ - c.f2);
  M(1, 1) = -gains_.mu * K / H_;
  if (!single_rotor_) {
    M(0, 3) = -c.F1;
    M(1, 3) = c.F2;
    // gamma' + (sigma K/Xi) gamma - (kappa/Xi) delta = F3 delta, delta' + (K/Xi) gamma = 0
    M(2, 2) = -gains_.sigma * K / Xi_;
    M(2, 3) = gyro_.kappa / Xi_ + c.F3;
    M(3, 2) = -K / Xi_;
  }
  return M;
}

Eigen::Matrix4d Section2::system_matrix_213(double lat, double vn, double ve) const {
  const Coefficients21 c = coefficients(lat, vn, ve);
  const double K = gains_.K;
  const double e1 = eps1_, w1 = omega1_;
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  // x1' = [eps1 + f1 + (eps1 H/K) f2] x1 + omega1 [1 + (H/K) f2] x2 + (K/Xi) F1 x4
  A(0, 0) = e1 + c.f1 + (e1 * H_ / K) * c.f2;
  A(0, 1) = w1 * (1.0 + (H_ / K) * c.f2);
  // x2' = -{omega1 - (K/(omega1 H)) [s - f2] + (eps1/omega1) [f1 + (eps1 H/K) f2]} x1
  //       + eps1 [1 - (H/K) f2] x2 - (K/Xi) [(eps1/omega1) F1 + (K/(omega1 H)) F2] x4
  A(1, 0) = -(w1 - (K / (w1 * H_)) * (s_ - c.f2) + (e1 / w1) * (c.f1 + (e1 * H_ / K) * c.f2));
  A(1, 1) = e1 * (1.0 - (H_ / K) * c.f2);
  if (!single_rotor_) {
    const double e2 = eps2_, w2 = omega2_;
    A(0, 3) = (K / Xi_) * c.F1;
    A(1, 3) = -(K / Xi_) * ((e1 / w1) * c.F1 + (K / (w1 * H_)) * c.F2);
    // x3' = eps2 x3 - [omega2 + (K/(omega2 Xi)) F3] x4, x4' = omega2 x3 + eps2 x4
    A(2, 2) = e2;
    A(2, 3) = -(w2 + (K / (w2 * Xi_)) * c.F3);
    A(3, 2) = w2;
    A(3, 3) = e2;
  }
  return A;
}

LyapunovForm216 Section2::form_216(double lat, double vn, double ve) const {
  const Coefficients21 c = coefficients(lat, vn, ve);
  const double K = gains_.K;
  const double e1 = eps1_, w1 = omega1_;
  LyapunovForm216 a;
  a.a11 = -(e1 + c.f1 + (e1 * H_ / K) * c.f2);
  a.a12 = 0.5 * ((e1 / w1) * c.f1 - (H_ / (w1 * K)) * (w1 * w1 - e1 * e1) * c.f2 - (K / (w1 * H_)) * (s_ - c.f2));
  a.a22 = -e1 * (1.0 - (H_ / K) * c.f2);
  if (!single_rotor_) {
    // 2 Xi in the denominators of a14, a24, a34* (the OCR misprints it as 2 eps).
    a.a14 = -(K / (2.0 * Xi_)) * c.F1;
    a.a24 = (K / (2.0 * Xi_)) * ((e1 / w1) * c.F1 + (K / (w1 * H_)) * c.F2);
    a.a33_star = -eps2_;
    a.a34_star = (K / (2.0 * omega2_ * Xi_)) * c.F3;
    a.a44_star = -eps2_;
  }
  return a;
}

Eigen::Matrix4d Section2::discriminant_217(const LyapunovForm216& a, double p) {
  Eigen::Matrix4d D;
  D << a.a11, a.a12, 0.0, a.a14,                    //
      a.a12, a.a22, 0.0, a.a24,                     //
      0.0, 0.0, p * a.a33_star, p * a.a34_star,     //
      a.a14, a.a24, p * a.a34_star, p * a.a44_star;
  return D;
}

Conditions219 Section2::conditions(double lat, double vn, double ve) const {
  const LyapunovForm216 a = form_216(lat, vn, ve);
  Conditions219 q{};
  q[kA11] = a.a11;
  q[kDelta] = a.a11 * a.a22 - a.a12 * a.a12;
  if (!single_rotor_) {
    q[kA33Star] = a.a33_star;
    q[kDeltaStar] = a.a33_star * a.a44_star - a.a34_star * a.a34_star;
  }
  return q;
}

double Section2::last_inequality_218(const LyapunovForm216& a, double p) {
  const double delta = a.a11 * a.a22 - a.a12 * a.a12;
  const double delta_star = a.a33_star * a.a44_star - a.a34_star * a.a34_star;
  return p * delta_star * delta +
         a.a33_star * (2.0 * a.a12 * a.a14 * a.a24 - a.a14 * a.a14 * a.a22 - a.a24 * a.a24 * a.a11);
}

double Section2::p_threshold(const LyapunovForm216& a) {
  const double delta = a.a11 * a.a22 - a.a12 * a.a12;
  const double delta_star = a.a33_star * a.a44_star - a.a34_star * a.a34_star;
  const double rest = a.a33_star * (2.0 * a.a12 * a.a14 * a.a24 - a.a14 * a.a14 * a.a22 - a.a24 * a.a24 * a.a11);
  const double dd = delta_star * delta;
  if (!(dd > 0.0)) return std::numeric_limits<double>::infinity();
  const double p = -rest / dd;
  return p > 0.0 ? p : 0.0;
}

}  // namespace gyrocosim::stability
