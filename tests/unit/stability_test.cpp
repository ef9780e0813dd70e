// Section 2 of the paper, formula by formula: each test ties one printed equation to another
// one (or to (1.7)) at fixed-seed random parameters and points, entry by entry.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/model/variational.hpp"
#include "gyrocosim/stability/section2.hpp"

namespace gs = gyrocosim::stability;
namespace gm = gyrocosim::model;
using gyrocosim::config::ConfigError;

namespace {

constexpr double kDeg = 0.017453292519943295;

struct Params {
  gm::GyroParams gyro;
  gm::LawGains gains;
  gm::EarthParams earth;
  double s = 0.0;
};

// The section-4 example with H = 1.
Params paper() {
  Params p;
  p.gyro.B = 0.70710678118654752;
  p.gyro.epsilon = 45.0 * kDeg;
  p.gyro.kappa = 0.0016;
  p.gains = {3.6, 0.005, 0.04};
  p.s = 4.0e-5;
  return p;
}

// Random parameters that satisfy (2.6) and (2.7); eps away from 45 deg so that H != Xi.
Params random_params(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Params p;
  p.gyro.B = 0.3 + 2.0 * u(rng);
  p.gyro.epsilon = (10.0 + 70.0 * u(rng)) * kDeg;
  p.gains.K = 0.5 + 10.0 * u(rng);
  p.gains.mu = 0.001 + 0.1 * u(rng);
  p.gains.sigma = 0.01 + 0.2 * u(rng);
  p.earth.rotation_rate = 7.292115e-5 * (0.5 + u(rng));
  p.earth.radius = 6.371e6 * (0.5 + u(rng));
  p.gyro.kappa = gs::kappa_lower_bound_27(p.gains) * (1.1 + 3.0 * u(rng));
  p.s = gs::s_lower_bound_26(p.gyro.H(), p.gains) * (1.1 + 10.0 * u(rng));
  return p;
}

struct Point {
  double lat, vn, ve;
};

Point random_point(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> lat(-89.0 * kDeg, 89.0 * kDeg), v(-1000.0, 1000.0);
  return {lat(rng), v(rng), v(rng)};
}

gs::Section2 make(const Params& p, gm::GyroModel kind = gm::GyroModel::two_rotor) {
  return gs::Section2(p.gyro, p.gains, p.earth, p.s, kind);
}

// Entry-wise comparison with a per-entry tolerance (so that a wrong sign in a small term of
// an entry is not hidden by the size of other entries).
void expect_matrix_near(const Eigen::Matrix4d& got, const Eigen::Matrix4d& want, const Eigen::Matrix4d& scale,
                        double rel, const char* what) {
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(got(i, j), want(i, j), rel * scale(i, j) + 1e-300) << what << " entry (" << i + 1 << ","
                                                                     << j + 1 << ")";
    }
  }
}

Eigen::Matrix4d abs_product(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b, const Eigen::Matrix4d& c) {
  return a.cwiseAbs() * b.cwiseAbs() * c.cwiseAbs();
}

// a12 as printed recombines omega1^2 - eps1^2 = sK/H - 2 eps1^2 and (K/(omega1 H)) s: the
// size of those terms bounds its rounding.
double a12_rounding_terms(const gs::Section2& m) {
  const double K = m.gains().K, H = m.H(), w1 = m.omega1(), e1 = m.eps1();
  return (H / (w1 * K)) * (w1 * w1 + e1 * e1) + (K / (w1 * H)) * m.s();
}

}  // namespace

TEST(Section2, Roots25Solve24) {
  std::mt19937_64 rng(20240601);
  for (int n = 0; n < 200; ++n) {
    const Params p = random_params(rng);
    const gs::Section2 m = make(p);
    const double H = p.gyro.H(), K = p.gains.K;
    for (const double sign : {1.0, -1.0}) {
      const std::complex<double> lambda(m.eps1(), sign * m.omega1());
      const std::complex<double> residual = lambda * lambda + (p.gains.mu * K / H) * lambda + p.s * K / H;
      EXPECT_LT(std::abs(residual), 1e-13 * (std::norm(lambda) + p.s * K / H)) << "(2.4) at sample " << n;
    }
    EXPECT_GT(m.omega1(), 0.0);
  }
}

TEST(Section2, Roots210Solve29) {
  std::mt19937_64 rng(20240602);
  for (int n = 0; n < 200; ++n) {
    const Params p = random_params(rng);
    const gs::Section2 m = make(p);
    const double Xi = p.gyro.Xi(), K = p.gains.K;
    for (const double sign : {1.0, -1.0}) {
      const std::complex<double> lambda(m.eps2(), sign * m.omega2());
      const std::complex<double> residual =
          lambda * lambda + (p.gains.sigma * K / Xi) * lambda + p.gyro.kappa * K / (Xi * Xi);
      EXPECT_LT(std::abs(residual), 1e-13 * (std::norm(lambda) + p.gyro.kappa * K / (Xi * Xi)))
          << "(2.9) at sample " << n;
    }
  }
}

TEST(Section2, PaperExampleConstants) {
  // Section 4 by hand: eps1 = -mu K/(2H) = -0.009, omega1^2 = sK/H - eps1^2 = 6.3e-5,
  // eps2 = -sigma K/(2 Xi) = -0.072, omega2^2 = kappa K/Xi^2 - eps2^2 = 5.76e-4.
  const gs::Section2 m = make(paper());
  EXPECT_NEAR(m.H(), 1.0, 1e-15);
  EXPECT_NEAR(m.Xi(), 1.0, 1e-15);
  EXPECT_NEAR(m.eps1(), -0.009, 1e-15);
  EXPECT_NEAR(m.omega1() * m.omega1(), 6.3e-5, 1e-17);
  EXPECT_NEAR(m.eps2(), -0.072, 1e-15);
  EXPECT_NEAR(m.omega2(), 0.024, 1e-14);
  EXPECT_NEAR(gs::s_lower_bound_26(1.0, paper().gains), 2.25e-5, 1e-19);
  EXPECT_NEAR(gs::kappa_lower_bound_27(paper().gains), 0.00144, 1e-17);
}

TEST(Section2, BoundOnSIsEnforced26) {
  Params p = paper();
  p.s = 2.25e-5 * (1.0 - 1e-6);  // just below mu^2 K/(4H)
  try {
    make(p);
    FAIL() << "s below (2.6) accepted";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("stability.s"), std::string::npos) << msg;
    EXPECT_NE(msg.find("violates (2.6)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("2.25e-05"), std::string::npos) << msg;
  }
  p.s = 2.25e-5;  // strict inequality
  EXPECT_THROW(make(p), ConfigError);
  p.s = 2.25e-5 * (1.0 + 1e-6);
  EXPECT_NO_THROW(make(p));
}

TEST(Section2, BoundOnKappaIsEnforced27) {
  Params p = paper();
  p.gyro.kappa = 0.00144 * (1.0 - 1e-6);  // just below sigma^2 K/4
  try {
    make(p);
    FAIL() << "kappa below (2.7) accepted";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("gyrosphere.kappa"), std::string::npos) << msg;
    EXPECT_NE(msg.find("violates (2.7)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0.00144"), std::string::npos) << msg;
  }
  p.gyro.kappa = 0.00144 * (1.0 + 1e-6);
  EXPECT_NO_THROW(make(p));
  // The single rotor has no spring: (2.7) does not apply.
  p.gyro.kappa = 0.0;
  p.gyro.epsilon = 0.0;
  EXPECT_NO_THROW(make(p, gm::GyroModel::single_rotor));
}

TEST(Section2, NonPositiveGainsAndMomentumAreRejected) {
  Params p = paper();
  p.gains.K = 0.0;
  EXPECT_THROW(make(p), ConfigError);
  p = paper();
  p.gyro.B = -1.0;
  EXPECT_THROW(make(p), ConfigError);
  p = paper();
  p.gyro.epsilon = 0.0;  // Xi = 0: no two-rotor analysis
  EXPECT_THROW(make(p), ConfigError);
}

TEST(Section2, InverseTransform212InvertsTransform211) {
  std::mt19937_64 rng(20240603);
  for (int n = 0; n < 200; ++n) {
    const gs::Section2 m = make(random_params(rng));
    const Eigen::Matrix4d T = m.transform_211(), Ti = m.inverse_transform_212();
    const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
    expect_matrix_near(T * Ti, I, T.cwiseAbs() * Ti.cwiseAbs(), 1e-13, "T * Tinv");
    expect_matrix_near(Ti * T, I, Ti.cwiseAbs() * T.cwiseAbs(), 1e-13, "Tinv * T");
  }
}

TEST(Section2, System22IsTheVariationalSystem17) {
  std::mt19937_64 rng(20240604);
  for (int n = 0; n < 300; ++n) {
    const Params p = random_params(rng);
    const gs::Section2 m = make(p);
    const Point x = random_point(rng);
    const Eigen::Matrix4d M = m.system_matrix_22(x.lat, x.vn, x.ve);
    const Eigen::Matrix4d A17 = gm::variational_matrix(p.gyro, p.earth, p.gains, x.lat, x.vn, x.ve);
    // (2.2) adds and subtracts s alpha: the entry (2,1) may round at the size of s.
    Eigen::Matrix4d scale = A17.cwiseAbs();
    scale(1, 0) += p.s;
    expect_matrix_near(M, A17, scale, 1e-13, "(2.2) vs (1.7)");
  }
}

TEST(Section2, Transform211CarriesSystem22Into213) {
  std::mt19937_64 rng(20240605);
  for (int n = 0; n < 300; ++n) {
    const gs::Section2 m = make(random_params(rng));
    const Point x = random_point(rng);
    const Eigen::Matrix4d T = m.transform_211(), Ti = m.inverse_transform_212();
    const Eigen::Matrix4d M = m.system_matrix_22(x.lat, x.vn, x.ve);
    const Eigen::Matrix4d A = m.system_matrix_213(x.lat, x.vn, x.ve);
    // x' = Tinv state' = Tinv M T x.
    Eigen::Matrix4d scale = abs_product(Ti, M, T);
    // The printed (2,1) entry groups omega1 - (K/(omega1 H)) s, which the product does not form.
    scale(1, 0) += m.omega1() + (m.gains().K / (m.omega1() * m.H())) * m.s();
    expect_matrix_near(Ti * M * T, A, scale, 1e-11, "Tinv M(2.2) T vs (2.13)");
  }
}

TEST(Section2, Form216IsMinusSymmetricPartOfPA) {
  std::mt19937_64 rng(20240606);
  std::uniform_real_distribution<double> log_p(-3.0, 3.0);
  for (int n = 0; n < 300; ++n) {
    const gs::Section2 m = make(random_params(rng));
    const Point x = random_point(rng);
    const double p = std::pow(10.0, log_p(rng));
    const Eigen::Matrix4d A = m.system_matrix_213(x.lat, x.vn, x.ve);
    const Eigen::Matrix4d P = Eigen::Vector4d(1.0, 1.0, p, p).asDiagonal();
    // V = -x^T P x / 2, so V' = -x^T P A x = x^T [-sym(P A)] x.
    const Eigen::Matrix4d PA = P * A;
    const Eigen::Matrix4d want = -0.5 * (PA + PA.transpose());
    const Eigen::Matrix4d scale = 0.5 * (PA.cwiseAbs() + PA.transpose().cwiseAbs());
    const gs::LyapunovForm216 a = m.form_216(x.lat, x.vn, x.ve);
    Eigen::Matrix4d got;
    got << a.a11, a.a12, 0.0, a.a14,                  //
        a.a12, a.a22, 0.0, a.a24,                     //
        0.0, 0.0, p * a.a33_star, p * a.a34_star,     //
        a.a14, a.a24, p * a.a34_star, p * a.a44_star;
    Eigen::Matrix4d tolerance = scale;
    tolerance(0, 1) += a12_rounding_terms(m);
    tolerance(1, 0) += a12_rounding_terms(m);
    expect_matrix_near(got, want, tolerance, 1e-11, "(2.16) vs -sym(P A)");
    EXPECT_TRUE(gs::Section2::discriminant_217(a, p) == got) << "(2.17) is the matrix of the form (2.15)";
  }
}

TEST(Section2, OcrMisprint2EpsInA14A24A34IsWrong) {
  // The OCR prints K/(2 eps) in a14, a24 and a34*; -sym(P A) needs K/(2 Xi). At eps != Xi
  // (any parameters but special ones) the OCR's version is off by the factor Xi/eps.
  Params p = paper();
  p.gyro.epsilon = 30.0 * kDeg;  // Xi = 2B sin eps = 0.7071, eps = 0.5236
  p.gyro.kappa = 0.003;
  const gs::Section2 m = make(p);
  const double lat = 40.0 * kDeg, vn = 300.0, ve = -200.0;
  const Eigen::Matrix4d A = m.system_matrix_213(lat, vn, ve);
  const gs::Coefficients21 c = m.coefficients(lat, vn, ve);
  const double K = p.gains.K, eps = p.gyro.epsilon;
  const double a14_ocr = -(K / (2.0 * eps)) * c.F1;
  const double a14_sym = -0.5 * (A(0, 3) + A(3, 0));
  const double a34_ocr = (K / (2.0 * m.omega2() * eps)) * c.F3;
  const double a34_sym = -0.5 * (A(2, 3) + A(3, 2));  // with p = 1
  EXPECT_GT(std::abs(a14_ocr - a14_sym), 0.1 * std::abs(a14_sym));
  EXPECT_GT(std::abs(a34_ocr - a34_sym), 0.1 * std::abs(a34_sym));
  const gs::LyapunovForm216 a = m.form_216(lat, vn, ve);
  EXPECT_NEAR(a.a14, a14_sym, 1e-14 * std::abs(a14_sym));
  EXPECT_NEAR(a.a34_star, a34_sym, 1e-12 * std::abs(a34_sym));
}

TEST(Section2, SylvesterMinorsOf217AreThe218Forms) {
  std::mt19937_64 rng(20240607);
  std::uniform_real_distribution<double> log_p(-4.0, 3.0);
  for (int n = 0; n < 300; ++n) {
    const gs::Section2 m = make(random_params(rng));
    const Point x = random_point(rng);
    const double p = std::pow(10.0, log_p(rng));
    const gs::LyapunovForm216 a = m.form_216(x.lat, x.vn, x.ve);
    const Eigen::Matrix4d D = gs::Section2::discriminant_217(a, p);
    const gs::Conditions219 q = m.conditions(x.lat, x.vn, x.ve);
    const double d1 = D(0, 0);
    const double d2 = D.topLeftCorner<2, 2>().determinant();
    const double d3 = D.topLeftCorner<3, 3>().determinant();
    const double d4 = D.determinant();
    const double delta_star_direct = Eigen::Matrix2d{{a.a33_star, a.a34_star}, {a.a34_star, a.a44_star}}.determinant();
    // Sizes of the terms of each minor, for the rounding tolerance.
    const double s2 = std::abs(a.a11 * a.a22) + a.a12 * a.a12;
    const double s_star = std::abs(a.a33_star * a.a44_star) + a.a34_star * a.a34_star;
    const double q_terms = std::abs(a.a33_star) * (2.0 * std::abs(a.a12 * a.a14 * a.a24) + a.a14 * a.a14 * std::abs(a.a22) +
                                                   a.a24 * a.a24 * std::abs(a.a11));
    const double s4 = p * (p * s_star * s2 + q_terms);
    EXPECT_EQ(q[gs::kA11], d1);
    EXPECT_NEAR(q[gs::kDelta], d2, 1e-13 * s2);
    EXPECT_NEAR(p * q[gs::kA33Star] * q[gs::kDelta], d3, 1e-12 * p * std::abs(a.a33_star) * s2);
    EXPECT_NEAR(q[gs::kDeltaStar], delta_star_direct, 1e-13 * s_star);
    EXPECT_NEAR(p * gs::Section2::last_inequality_218(a, p), d4, 1e-10 * s4) << "sample " << n << " p " << p;
  }
}

TEST(Section2, PThresholdSeparatesTheLastInequality218) {
  // At points where (2.19) holds, p slightly above the threshold satisfies the last
  // inequality of (2.18) and p slightly below does not.
  std::mt19937_64 rng(20240608);
  int checked = 0;
  for (int n = 0; n < 2000 && checked < 100; ++n) {
    const gs::Section2 m = make(random_params(rng));
    const Point x = random_point(rng);
    const gs::Conditions219 q = m.conditions(x.lat, x.vn, x.ve);
    if (!(q[0] > 0 && q[1] > 0 && q[2] > 0 && q[3] > 0)) continue;
    const gs::LyapunovForm216 a = m.form_216(x.lat, x.vn, x.ve);
    const double p = gs::Section2::p_threshold(a);
    ASSERT_TRUE(std::isfinite(p));
    if (!(p > 0.0)) continue;
    ++checked;
    EXPECT_GT(gs::Section2::last_inequality_218(a, p * (1.0 + 1e-6)), 0.0);
    EXPECT_LT(gs::Section2::last_inequality_218(a, p * (1.0 - 1e-6)), 0.0);
  }
  EXPECT_GE(checked, 20) << "too few random points where (2.19) holds";
}

TEST(Section2, ConditionsAtPaperPointsByHand) {
  // At phi = 0, v = 0: f1 = 0, f2 = U; a11 = -eps1 (1 + H U/K), a22 = -eps1 (1 - H U/K),
  // a12 = (1/2) {-(H/(omega1 K)) (omega1^2 - eps1^2) U - (K/(omega1 H)) (s - U)}, F3 = U,
  // a34* = K U/(2 omega2), Delta* = eps2^2 - a34*^2.
  const gs::Section2 m = make(paper());
  const double U = 7.292115e-5, w1 = std::sqrt(6.3e-5);
  const double a11 = 0.009 * (1.0 + U / 3.6), a22 = 0.009 * (1.0 - U / 3.6);
  const double a12 = 0.5 * (-(1.0 / (w1 * 3.6)) * (6.3e-5 - 8.1e-5) * U - (3.6 / w1) * (4.0e-5 - U));
  const double a34 = 3.6 * U / (2.0 * 0.024);
  const gs::Conditions219 q = m.conditions(0.0, 0.0, 0.0);
  EXPECT_NEAR(q[gs::kA11], a11, 1e-16);
  EXPECT_NEAR(q[gs::kDelta], a11 * a22 - a12 * a12, 1e-17);
  EXPECT_NEAR(q[gs::kA33Star], 0.072, 1e-16);
  EXPECT_NEAR(q[gs::kDeltaStar], 0.072 * 0.072 - a34 * a34, 1e-16);
}

TEST(Section3, SingleRotorIsTheTwoByTwoBlock) {
  std::mt19937_64 rng(20240609);
  for (int n = 0; n < 200; ++n) {
    Params p = random_params(rng);
    p.gyro.epsilon = 0.0;
    p.gyro.kappa = 0.0;
    p.s = gs::s_lower_bound_26(2.0 * p.gyro.B, p.gains) * 3.0;
    const gs::Section2 m = make(p, gm::GyroModel::single_rotor);
    ASSERT_EQ(m.condition_count(), 2);
    EXPECT_DOUBLE_EQ(m.H(), 2.0 * p.gyro.B);
    const Point x = random_point(rng);
    const Eigen::Matrix4d M = m.system_matrix_22(x.lat, x.vn, x.ve);
    const Eigen::Matrix2d A32 = gm::single_rotor_variational_matrix(p.gyro, p.earth, p.gains, x.lat, x.vn, x.ve);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        EXPECT_NEAR(M(i, j), A32(i, j), 1e-13 * (std::abs(A32(i, j)) + (i == 1 && j == 0 ? p.s : 0.0)));
      }
    }
    const Eigen::Matrix2d T = m.transform_211().topLeftCorner<2, 2>();
    const Eigen::Matrix2d Ti = m.inverse_transform_212().topLeftCorner<2, 2>();
    const Eigen::Matrix2d A = m.system_matrix_213(x.lat, x.vn, x.ve).topLeftCorner<2, 2>();
    const Eigen::Matrix2d scale = Ti.cwiseAbs() * M.topLeftCorner<2, 2>().cwiseAbs() * T.cwiseAbs();
    const Eigen::Matrix2d got = Ti * M.topLeftCorner<2, 2>() * T;
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        const double extra = i == 1 && j == 0 ? m.omega1() + (p.gains.K / (m.omega1() * m.H())) * p.s : 0.0;
        EXPECT_NEAR(got(i, j), A(i, j), 1e-11 * (scale(i, j) + extra));
      }
    }
    // (3.3) uses a11, a12, a22 of (2.16): -sym(A) of the 2x2 block.
    const gs::LyapunovForm216 a = m.form_216(x.lat, x.vn, x.ve);
    EXPECT_NEAR(a.a11, -A(0, 0), 1e-14 * std::abs(A(0, 0)));
    EXPECT_NEAR(a.a22, -A(1, 1), 1e-14 * std::abs(A(1, 1)));
    EXPECT_NEAR(a.a12, -0.5 * (A(0, 1) + A(1, 0)), 1e-11 * (std::abs(A(0, 1)) + std::abs(A(1, 0)) + a12_rounding_terms(m)));
  }
}
