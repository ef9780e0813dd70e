#pragma once
// Section 2 of the paper: the Lyapunov function that gives sufficient conditions (2.19) for
// asymptotic stability of the equilibrium (1.6), written formula by formula from (2.1)-(2.18).
// Section 3 (single rotor) is the same construction restricted to (alpha, beta) = (x1, x2).
#include <array>

#include <Eigen/Dense>

#include "gyrocosim/model/types.hpp"

namespace gyrocosim::stability {

// (2.1): the time-varying coefficients of (1.7) at latitude lat [rad] and velocity (vn, ve) [m/s].
// For the single rotor delta = 0, so F1, F2, F3 (which only multiply delta) are set to 0.
struct Coefficients21 {
  double f1 = 0.0, f2 = 0.0, F1 = 0.0, F2 = 0.0, F3 = 0.0;
};

// The coefficients of the quadratic form (2.15), (2.16), with a33 = p a33*, a34 = p a34*,
// a44 = p a44*; a13 = a23 = 0.
struct LyapunovForm216 {
  double a11 = 0.0, a12 = 0.0, a14 = 0.0, a22 = 0.0, a24 = 0.0;
  double a33_star = 0.0, a34_star = 0.0, a44_star = 0.0;
};

// The quantities of (2.19): a11, Delta = a11 a22 - a12^2, a33*, Delta* = a33* a44* - a34*^2.
// For the single rotor only the first two are defined ((3.3)).
enum ConditionIndex : int { kA11 = 0, kDelta = 1, kA33Star = 2, kDeltaStar = 3 };
using Conditions219 = std::array<double, 4>;

// The constants of sections 2-3 for one parameter set. The constructor validates the
// parameters and throws config::ConfigError naming the key, its value and the bound:
// gyrosphere.B > 0, correction.K > 0, earth.radius > 0, (2.6) on stability.s and, for the
// two-rotor gyrosphere, 0 < eps < 90 deg and (2.7) on gyrosphere.kappa.
class Section2 {
 public:
  Section2(const model::GyroParams& gyro, const model::LawGains& gains, const model::EarthParams& earth,
           double s, model::GyroModel kind);

  bool single_rotor() const { return single_rotor_; }
  // 2 for the single rotor ((3.3)), 4 for the two-rotor gyrosphere ((2.19)).
  int condition_count() const { return single_rotor_ ? 2 : 4; }

  double H() const { return H_; }
  double Xi() const { return Xi_; }
  double s() const { return s_; }
  double eps1() const { return eps1_; }      // (2.5)
  double omega1() const { return omega1_; }  // (2.5)
  double eps2() const { return eps2_; }      // (2.10); two-rotor only
  double omega2() const { return omega2_; }  // (2.10); two-rotor only
  const model::GyroParams& gyro() const { return gyro_; }
  const model::LawGains& gains() const { return gains_; }
  const model::EarthParams& earth() const { return earth_; }

  Coefficients21 coefficients(double lat, double vn, double ve) const;  // (2.1)

  // Two-rotor, x = (x1..x4), state = (alpha, beta, gamma, delta). Single rotor: the upper-left
  // 2x2 block is the section-3 transform and the rest is the identity.
  Eigen::Matrix4d transform_211() const;          // state = T x
  Eigen::Matrix4d inverse_transform_212() const;  // x = Tinv state, the paper's formulas
  // (2.2) as state' = M state: its left side with the free constant s moved to the right.
  // Single rotor: the 2x2 block of (3.2), zeros elsewhere.
  Eigen::Matrix4d system_matrix_22(double lat, double vn, double ve) const;
  // (2.13) as x' = A x, the paper's printed entries. Single rotor: 2x2 block, zeros elsewhere.
  Eigen::Matrix4d system_matrix_213(double lat, double vn, double ve) const;

  LyapunovForm216 form_216(double lat, double vn, double ve) const;
  // (2.17): the discriminant of the form (2.15) for a given p of (2.14).
  static Eigen::Matrix4d discriminant_217(const LyapunovForm216& a, double p);
  // (2.19) at one point; entries 2, 3 are 0 for the single rotor (never read: condition_count()).
  Conditions219 conditions(double lat, double vn, double ve) const;
  // The last inequality of (2.18): p Delta* Delta + a33* (2 a12 a14 a24 - a14^2 a22 - a24^2 a11).
  static double last_inequality_218(const LyapunovForm216& a, double p);
  // The p above which that inequality holds at this point, -a33* Q / (Delta* Delta) clamped
  // at 0; +infinity when Delta* Delta <= 0 (no p helps). Two-rotor only.
  static double p_threshold(const LyapunovForm216& a);

 private:
  model::GyroParams gyro_;
  model::LawGains gains_;
  model::EarthParams earth_;
  double s_ = 0.0;
  bool single_rotor_ = false;
  double H_ = 0.0, Xi_ = 0.0;
  double eps1_ = 0.0, omega1_ = 0.0, eps2_ = 0.0, omega2_ = 0.0;
};

// The lower bound (2.6) on s, mu^2 K / (4H), and the lower bound (2.7) on kappa, sigma^2 K / 4.
double s_lower_bound_26(double H, const model::LawGains& gains);
double kappa_lower_bound_27(const model::LawGains& gains);

}  // namespace gyrocosim::stability
