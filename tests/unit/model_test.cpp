// The model's small pieces: the gyro constants, the geographic frame's rates, the
// measurement, the guards of (1.1) and the frozen-time eigenvalues.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "gyrocosim/model/earth.hpp"
#include "gyrocosim/model/gyrosphere.hpp"
#include "gyrocosim/model/variational.hpp"

namespace {

using namespace gyrocosim::model;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

TEST(GyroParams, RestValuesOfHAndXi) {
  GyroParams g;
  g.B = 1.5;
  g.epsilon = 30 * kDeg;
  EXPECT_NEAR(g.H(), 2 * 1.5 * std::sqrt(3.0) / 2, 1e-15);
  EXPECT_NEAR(g.Xi(), 2 * 1.5 * 0.5, 1e-15);
  const GyroParams section4;  // defaults: B = 1/sqrt(2), eps = 45 deg give H = Xi = 1
  EXPECT_NEAR(section4.H(), 1.0, 1e-15);
  EXPECT_NEAR(section4.Xi(), 1.0, 1e-15);
}

// Unit vectors east, north, up of the geographic frame, in a non-rotating frame, at latitude
// lat and inertial longitude lon (the Earth turns under it at U).
Eigen::Matrix3d enu_basis(double lat, double lon) {
  Eigen::Matrix3d e;
  e.col(0) << -std::sin(lon), std::cos(lon), 0.0;
  e.col(1) << -std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat);
  e.col(2) << std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat);
  return e;
}

// u1, u2, u3 are the inertial angular velocity of the frame xi eta zeta in its own axes. Get it
// from geometry: [omega]x = E^T dE/dt along phi' = lat_rate, lon' = lon_rate + U.
TEST(Earth, FrameRatesAreTheAngularVelocityOfTheGeographicFrame) {
  const EarthParams earth;
  const double lats[] = {0.0, 35 * kDeg, -60 * kDeg, 85 * kDeg};
  const double speeds[][2] = {{0, 0}, {600, 0}, {0, 600}, {-420, 330}, {250, -600}};
  for (double lat : lats) {
    for (const auto& v : speeds) {
      const double vn = v[0], ve = v[1];
      const double dlat = lat_rate(earth, vn);
      const double dlon = lon_rate(earth, lat, ve) + earth.rotation_rate;
      const double h = 0.01;  // [s]: truncation (h omega)^2/6 < 2e-11 relative, rounding ~1e-16/h
      const Eigen::Matrix3d e_dot =
          (enu_basis(lat + dlat * h, 0.3 + dlon * h) - enu_basis(lat - dlat * h, 0.3 - dlon * h)) / (2 * h);
      const Eigen::Matrix3d omega = enu_basis(lat, 0.3).transpose() * e_dot;
      const FrameRates u = frame_rates(earth, lat, vn, ve);
      const std::string where = "lat " + std::to_string(lat / kDeg) + " vn " + std::to_string(vn) + " ve " + std::to_string(ve);
      EXPECT_NEAR(u.u1, omega(2, 1), 1e-13) << where;
      EXPECT_NEAR(u.u2, omega(0, 2), 1e-13) << where;
      EXPECT_NEAR(u.u3, omega(1, 0), 1e-13) << where;
    }
  }
}

TEST(Earth, KinematicsAndTheirGuard) {
  EarthParams earth;
  earth.radius = 2.0e6;
  EXPECT_DOUBLE_EQ(lat_rate(earth, 400.0), 400.0 / 2.0e6);
  EXPECT_DOUBLE_EQ(lon_rate(earth, 60 * kDeg, 300.0), 300.0 / (2.0e6 * std::cos(60 * kDeg)));
  EXPECT_THROW(lon_rate(earth, 100 * kDeg, 1.0), std::domain_error);
  EXPECT_THROW(lon_rate(earth, std::numeric_limits<double>::quiet_NaN(), 1.0), std::domain_error);
}

TEST(Gyrosphere, MeasureGivesBetaGammaAndPsiPlusAlpha) {
  const Measurement m = measure(GyroAngles{0.1, -0.2, 0.3, 0.4}, 1.25);
  EXPECT_EQ(m.beta, -0.2);
  EXPECT_EQ(m.gamma, 0.3);
  EXPECT_DOUBLE_EQ(m.psi_plus_alpha, 1.35);
}

// A message must name the quantity, its value and the guard.
template <class F>
std::string singularity_message(F&& call) {
  try {
    call();
  } catch (const SingularityError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no SingularityError";
  return {};
}

TEST(Gyrosphere, RatesStopAtEverySingularityWithAClearMessage) {
  const GyroParams gyro;  // eps = 45 deg
  const EarthParams earth;
  const Torques m{0.1, 0.2, 0.3, 0.4};
  const GyroAngles tilted{0.0, kPi / 2 - 1e-8, 0.0, 0.0};
  std::string msg = singularity_message([&] { two_rotor_rates(gyro, earth, tilted, 0.5, 1, 1, m); });
  EXPECT_NE(msg.find("cos(beta)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("min_cos_beta"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1e-06"), std::string::npos) << msg;
  msg = singularity_message([&] { single_rotor_rates(gyro, earth, tilted, 0.5, 1, 1, m); });
  EXPECT_NE(msg.find("cos(beta)"), std::string::npos) << msg;

  const GyroAngles closed{0.0, 0.0, 0.0, gyro.epsilon - 1e-9};  // rotor axes parallel: Xi* = 0
  msg = singularity_message([&] { two_rotor_rates(gyro, earth, closed, 0.5, 1, 1, m); });
  EXPECT_NE(msg.find("sin(eps - delta)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("min_sin_eps_minus_delta"), std::string::npos) << msg;

  const GyroAngles opposed{0.0, 0.0, 0.0, gyro.epsilon - kPi / 2 + 1e-9};  // anti-parallel: H* = 0
  msg = singularity_message([&] { two_rotor_rates(gyro, earth, opposed, 0.5, 1, 1, m); });
  EXPECT_NE(msg.find("cos(eps - delta)"), std::string::npos) << msg;

  for (double lat : {kPi / 2 - 1e-9, -kPi / 2 + 1e-9, 100 * kDeg}) {
    msg = singularity_message([&] { two_rotor_rates(gyro, earth, GyroAngles{}, lat, 1, 1, m); });
    EXPECT_NE(msg.find("cos(lat)"), std::string::npos) << msg;
    msg = singularity_message([&] { single_rotor_rates(gyro, earth, GyroAngles{}, lat, 1, 1, m); });
    EXPECT_NE(msg.find("min_cos_lat"), std::string::npos) << msg;
  }

  // A guard is a setting: just inside the default guard is fine, a wider guard stops earlier.
  const GyroAngles near{0.0, kPi / 2 - 1e-3, 0.0, 0.0};
  EXPECT_NO_THROW(two_rotor_rates(gyro, earth, near, 0.5, 1, 1, m));
  SingularityGuard wide;
  wide.min_cos_beta = 1e-2;
  EXPECT_THROW(two_rotor_rates(gyro, earth, near, 0.5, 1, 1, m, wide), SingularityError);
}

TEST(Gyrosphere, NonFiniteInputsAreRefusedByName) {
  const GyroParams gyro;
  const EarthParams earth;
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    for (int which = 0; which < 11; ++which) {
      GyroAngles x{0.1, 0.1, 0.1, 0.1};
      double lat = 0.5, vn = 10, ve = 10;
      Torques m{0.1, 0.1, 0.1, 0.1};
      double* slots[] = {&x.alpha, &x.beta, &x.gamma, &x.delta, &lat, &vn, &ve, &m.m_zeta, &m.m_xstar, &m.m_z, &m.m_y1};
      const char* names[] = {"alpha", "beta", "gamma", "delta", "lat", "v_N", "v_E", "M_zeta", "M_x*", "M_z", "M_y1"};
      *slots[which] = bad;
      const std::string msg = singularity_message([&] { two_rotor_rates(gyro, earth, x, lat, vn, ve, m); });
      EXPECT_NE(msg.find(std::string(names[which]) + " = "), std::string::npos) << msg;
      EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
      EXPECT_THROW(single_rotor_rates(gyro, earth, x, lat, vn, ve, m), SingularityError) << names[which];
    }
  }
}

// Near (but inside) the guards the rates are finite, however large.
TEST(Gyrosphere, RatesStayFiniteJustInsideTheGuards) {
  const GyroParams gyro;
  const EarthParams earth;
  const Torques m{1e3, -1e3, 1e3, -1e3};
  const GyroAngles x{3.0, kPi / 2 - 2e-6, -3.0, gyro.epsilon - 2e-6};
  const GyroRates r = two_rotor_rates(gyro, earth, x, kPi / 2 - 2e-6, 600, 600, m);
  for (double rate : {r.alpha, r.beta, r.gamma, r.delta}) EXPECT_TRUE(std::isfinite(rate));
}

// Section 3: the single-rotor rates are the first two equations of (1.1) with H* = 2B; the
// torques M_z and M_y1 and the angles gamma, delta take no part.
TEST(Gyrosphere, SingleRotorRatesAreTheFirstTwoEquationsWithHEqualTwoB) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  GyroParams gyro;
  gyro.B = 0.8;
  gyro.epsilon = 0.0;
  const EarthParams earth;
  for (int i = 0; i < 200; ++i) {
    const GyroAngles x{3 * u(rng), 1.2 * u(rng), 0.0, 0.0};
    const double lat = 1.4 * u(rng), vn = 600 * u(rng), ve = 600 * u(rng);
    const Torques m{u(rng), u(rng), u(rng), u(rng)};
    const GyroRates r = single_rotor_rates(gyro, earth, x, lat, vn, ve, m);
    EXPECT_EQ(r.gamma, 0.0);
    EXPECT_EQ(r.delta, 0.0);
    const double h = 2 * gyro.B;
    const double u1 = -vn / earth.radius;
    const double u2 = earth.rotation_rate * std::cos(lat) + ve / earth.radius;
    const double u3 = earth.rotation_rate * std::sin(lat) + ve / earth.radius * std::tan(lat);
    const double ca = std::cos(x.alpha), sa = std::sin(x.alpha), cb = std::cos(x.beta), sb = std::sin(x.beta);
    // H beta' cos b + H (u1 cos a cos b + u2 sin a cos b) = M_zeta
    EXPECT_NEAR(h * r.beta * cb + h * (u1 * ca * cb + u2 * sa * cb), m.m_zeta, 1e-13);
    // H (alpha' cos b + u1 sin a sin b - u2 cos a sin b + u3 cos b) = M_x*
    EXPECT_NEAR(h * (r.alpha * cb + u1 * sa * sb - u2 * ca * sb + u3 * cb), m.m_xstar, 1e-13);
    // gamma, delta, M_z, M_y1 do not enter
    const GyroRates other = single_rotor_rates(gyro, earth, GyroAngles{x.alpha, x.beta, 0.7, -0.3}, lat, vn, ve,
                                               Torques{m.m_zeta, m.m_xstar, 5.0, -5.0});
    EXPECT_EQ(other.alpha, r.alpha);
    EXPECT_EQ(other.beta, r.beta);
  }
}

// With U = 0 and at rest (1.7) splits into (2.3)-type and (2.8) blocks; (2.8)'s
// characteristic equation (2.9) has the roots eps2 +- i omega2 of (2.10).
TEST(Variational, FrozenEigenvaluesMatchTwoTenWhenTheEarthStands) {
  const GyroParams gyro;  // H = Xi = 1
  EarthParams still;
  still.rotation_rate = 0.0;
  const LawGains gains{3.6, 0.005, 0.04};
  const Eigen::Vector4cd values = frozen_eigenvalues(variational_matrix(gyro, still, gains, 0.7, 0.0, 0.0));
  const double xi = gyro.Xi(), h = gyro.H(), k = gains.K;
  const double eps2 = -gains.sigma * k / (2 * xi);
  const double omega2 = std::sqrt(gyro.kappa * k / (xi * xi) - eps2 * eps2);
  // Sorted by real part, then imaginary part: -mu K/H, then the (2.10) pair, then 0.
  EXPECT_NEAR(values(0).real(), eps2, 1e-14);
  EXPECT_NEAR(values(0).imag(), -omega2, 1e-14);
  EXPECT_NEAR(values(1).real(), eps2, 1e-14);
  EXPECT_NEAR(values(1).imag(), omega2, 1e-14);
  EXPECT_NEAR(values(2).real(), -gains.mu * k / h, 1e-14);
  EXPECT_NEAR(values(2).imag(), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(values(3)), 0.0, 1e-14);
}

// At rest the alpha-beta block of (1.7) has the characteristic equation
// lambda^2 + (mu K/H) lambda + (K/H + U cos phi) U cos phi = 0.
TEST(Variational, FrozenEigenvaluesOfTheAlphaBetaBlockAtRest) {
  const GyroParams gyro;
  const EarthParams earth;
  const LawGains gains{3.6, 0.005, 0.04};
  const double lat = 60 * kDeg;
  Eigen::Matrix4d a = variational_matrix(gyro, earth, gains, lat, 0.0, 0.0);
  a(0, 3) = 0.0;  // decouple delta so that the blocks separate
  const Eigen::Vector4cd values = frozen_eigenvalues(a);
  const double b = gains.mu * gains.K / gyro.H();
  const double uc = earth.rotation_rate * std::cos(lat);
  const double c = (gains.K / gyro.H() + uc) * uc;
  const double expected_imag = std::sqrt(c - b * b / 4);
  int matched = 0;
  for (int i = 0; i < 4; ++i) {
    if (std::fabs(values(i).real() + b / 2) < 1e-12 && std::fabs(std::fabs(values(i).imag()) - expected_imag) < 1e-12) {
      ++matched;
    }
  }
  EXPECT_EQ(matched, 2) << values.transpose();
}

TEST(Variational, SingleRotorMatrixIsTheFirstTwoRowsOfOneSevenWithoutDelta) {
  GyroParams single;
  single.B = 0.5;
  single.epsilon = 0.0;
  GyroParams two = single;
  two.epsilon = 1e-300;  // Xi -> 0 but finite entries: (1.7)'s alpha-beta block with H = 2B
  const EarthParams earth;
  const LawGains gains{2.0, 0.1, 0.2};
  const Eigen::Matrix2d a = single_rotor_variational_matrix(single, earth, gains, 0.8, 300.0, -200.0);
  const Eigen::Matrix4d full = variational_matrix(two, earth, gains, 0.8, 300.0, -200.0);
  EXPECT_NEAR(a(0, 0), full(0, 0), 1e-18);
  EXPECT_NEAR(a(0, 1), full(0, 1), 1e-15);
  EXPECT_NEAR(a(1, 0), full(1, 0), 1e-18);
  EXPECT_NEAR(a(1, 1), full(1, 1), 1e-15);
}

TEST(Variational, NonFiniteMatrixIsRefused) {
  Eigen::Matrix4d a = Eigen::Matrix4d::Identity();
  a(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(frozen_eigenvalues(a), std::invalid_argument);
}

}  // namespace
