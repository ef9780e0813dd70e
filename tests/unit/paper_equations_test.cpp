// Ties the model and the law to the paper's equations (1.1)-(1.7) and (3.2), written out
// again here from MODEL.md, independently of the code under test.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/laws/correction_law.hpp"
#include "gyrocosim/laws/roitenberg1965.hpp"
#include "gyrocosim/model/gyrosphere.hpp"
#include "gyrocosim/model/plant.hpp"
#include "gyrocosim/model/variational.hpp"

namespace {

using namespace gyrocosim;
using model::EarthParams;
using model::GyroAngles;
using model::GyroParams;
using model::GyroRates;
using model::LawGains;
using model::Torques;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Section 4: H = 1, K/H = 3.6, mu = 0.005, H/Xi = 1, kappa/Xi = 0.0016, sigma = 0.04.
GyroParams section4_gyro() {
  GyroParams g;
  g.B = 1.0 / std::sqrt(2.0);
  g.epsilon = 45.0 * kDeg;
  g.kappa = 0.0016;
  return g;
}
LawGains section4_gains() { return LawGains{3.6, 0.005, 0.04}; }

struct Case {
  GyroParams gyro;
  EarthParams earth;
  LawGains gains;
  GyroAngles x;
  double lat, vn, ve;
};

// Random gyro, law and motion; half of the cases with a fast, small "Earth" so that the
// rotation and transport terms are as large as the gain terms and a wrong sign in any of
// them shows far above rounding.
Case random_case(std::mt19937_64& rng, int i) {
  auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  Case c;
  c.gyro.B = uniform(0.3, 2.0);
  c.gyro.epsilon = uniform(0.2, 1.3);
  c.gyro.kappa = uniform(0.0, 0.5);
  if (i % 2 == 1) c.earth = EarthParams{uniform(0.05, 0.5), uniform(2e3, 2e4)};
  c.gains = LawGains{uniform(0.3, 5.0), uniform(0.0, 0.5), uniform(0.0, 0.5)};
  c.x.alpha = uniform(-kPi, kPi);
  c.x.beta = uniform(-1.3, 1.3);
  c.x.gamma = uniform(-kPi, kPi);
  c.x.delta = c.gyro.epsilon - uniform(0.1, 1.45);  // eps - delta inside (0, 90) deg
  c.lat = uniform(-1.45, 1.45);
  c.vn = uniform(-600.0, 600.0);
  c.ve = uniform(-600.0, 600.0);
  return c;
}

// The closed loop: (1.2)-(1.3) fed with what the platform measures and the true v, phi.
Torques law_torques(const Case& c, const GyroAngles& x) {
  const double psi = std::atan2(c.ve, c.vn);
  const double v = std::hypot(c.vn, c.ve);
  return laws::roitenberg1965(laws::roitenberg_constants(c.gyro, c.gains, c.earth), model::measure(x, psi), v,
                              c.lat);
}

GyroRates closed_loop_rates(const Case& c, const GyroAngles& x) {
  return model::two_rotor_rates(c.gyro, c.earth, x, c.lat, c.vn, c.ve, law_torques(c, x));
}

// A residual and the sum of the magnitudes of its terms, the scale its rounding error has.
struct Residual {
  double value = 0.0;
  double scale = 0.0;
  void add(double term) {
    value += term;
    scale += std::fabs(term);
  }
};

void expect_vanishes(const Residual& r, const char* what, int i) {
  EXPECT_LE(std::fabs(r.value), 1e-12 * r.scale) << what << " case " << i << ": residual " << r.value
                                                   << " of terms summing to " << r.scale;
}

TEST(Equations11, ComputedRatesSatisfyEveryEquationOfOneOne) {
  std::mt19937_64 rng(20240611);
  for (int i = 0; i < 2000; ++i) {
    const Case c = random_case(rng, i);
    std::uniform_real_distribution<double> torque(-3.0, 3.0);
    const Torques m{torque(rng), torque(rng), torque(rng), torque(rng)};
    const GyroRates r = model::two_rotor_rates(c.gyro, c.earth, c.x, c.lat, c.vn, c.ve, m);
    const double R = c.earth.radius, U = c.earth.rotation_rate;
    const double u1 = -c.vn / R, u2 = U * std::cos(c.lat) + c.ve / R,
                 u3 = U * std::sin(c.lat) + (c.ve / R) * std::tan(c.lat);
    const double ca = std::cos(c.x.alpha), sa = std::sin(c.x.alpha);
    const double cb = std::cos(c.x.beta), sb = std::sin(c.x.beta);
    const double hs = 2 * c.gyro.B * std::cos(c.gyro.epsilon - c.x.delta);
    const double xs = 2 * c.gyro.B * std::sin(c.gyro.epsilon - c.x.delta);
    const double hs_dot = 2 * c.gyro.B * std::sin(c.gyro.epsilon - c.x.delta) * r.delta;  // d/dt of H*
    Residual e1, e2, e3, e4;
    // [H* sin beta]' + H*(u1 cos a cos b + u2 sin a cos b) = M_zeta
    e1.add(hs_dot * sb);
    e1.add(hs * cb * r.beta);
    e1.add(hs * u1 * ca * cb);
    e1.add(hs * u2 * sa * cb);
    e1.add(-m.m_zeta);
    // H*(alpha' cos b + u1 sin a sin b - u2 cos a sin b + u3 cos b) = M_x*
    e2.add(hs * r.alpha * cb);
    e2.add(hs * u1 * sa * sb);
    e2.add(-hs * u2 * ca * sb);
    e2.add(hs * u3 * cb);
    e2.add(-m.m_xstar);
    // [H*]' = M_z
    e3.add(hs_dot);
    e3.add(-m.m_z);
    // Xi*(alpha' sin b + gamma' - u1 sin a cos b + u2 cos a cos b + u3 sin b) = kappa sin d cos d - M_y1
    e4.add(xs * r.alpha * sb);
    e4.add(xs * r.gamma);
    e4.add(-xs * u1 * sa * cb);
    e4.add(xs * u2 * ca * cb);
    e4.add(xs * u3 * sb);
    e4.add(-c.gyro.kappa * std::sin(c.x.delta) * std::cos(c.x.delta));
    e4.add(m.m_y1);
    expect_vanishes(e1, "(1.1) first", i);
    expect_vanishes(e2, "(1.1) second", i);
    expect_vanishes(e3, "(1.1) third", i);
    expect_vanishes(e4, "(1.1) fourth", i);
  }
}

// The residuals of (1.5), with MODEL.md's misprint fix in the second equation; returns the
// OCR's version of the (H* - H)(...) term of the second equation separately.
struct Residuals15 {
  Residual r1, r2, r3, r4;
  double second_bracket_term = 0.0;  // (H* - H)(-(v_N/R) sin a sin b - (v_E/R) cos a sin b + U sin phi cos b)
};

Residuals15 residuals15(const Case& c, const GyroRates& r) {
  const double R = c.earth.radius, U = c.earth.rotation_rate, K = c.gains.K;
  const double cp = std::cos(c.lat), sp = std::sin(c.lat), tp = std::tan(c.lat);
  const double ca = std::cos(c.x.alpha), sa = std::sin(c.x.alpha);
  const double cb = std::cos(c.x.beta), sb = std::sin(c.x.beta);
  const double H = 2 * c.gyro.B * std::cos(c.gyro.epsilon);
  const double Xi = 2 * c.gyro.B * std::sin(c.gyro.epsilon);
  const double hs = 2 * c.gyro.B * std::cos(c.gyro.epsilon - c.x.delta);
  const double xs = 2 * c.gyro.B * std::sin(c.gyro.epsilon - c.x.delta);
  const double hs_dot = 2 * c.gyro.B * std::sin(c.gyro.epsilon - c.x.delta) * r.delta;
  const double vN = c.vn / R, vE = c.ve / R;
  Residuals15 out;
  // (H* sin b)' + (H* - H)(-(v_N/R) cos a cos b + (v_E/R) sin a cos b) + H* U cos phi sin a cos b + mu K sin b = 0
  out.r1.add(hs_dot * sb + hs * cb * r.beta);
  out.r1.add((hs - H) * (-vN * ca * cb + vE * sa * cb));
  out.r1.add(hs * U * cp * sa * cb);
  out.r1.add(c.gains.mu * K * sb);
  // H* alpha' cos b - H* U cos phi cos a sin b + (H* - H)(...) + H* (v_E/R) tan phi cos b
  //   - H (v_E/R) tan phi cos a cos b - H (v_N/R) tan phi sin a cos b - K sin b = 0
  out.second_bracket_term = (hs - H) * (-vN * sa * sb - vE * ca * sb + U * sp * cb);
  out.r2.add(hs * r.alpha * cb);
  out.r2.add(-hs * U * cp * ca * sb);
  out.r2.add(out.second_bracket_term);
  out.r2.add(hs * vE * tp * cb);
  out.r2.add(-H * vE * tp * ca * cb);
  out.r2.add(-H * vN * tp * sa * cb);
  out.r2.add(-K * sb);
  // H*' + K sin gamma = 0
  out.r3.add(hs_dot);
  out.r3.add(K * std::sin(c.x.gamma));
  // Xi*(alpha' sin b + gamma') - kappa sin d cos d + (Xi* - Xi)((v_N/R) sin a cos b + (v_E/R) cos a cos b + U sin phi sin b)
  //   + Xi* U cos phi cos a cos b - Xi U cos phi cos b + Xi* (v_E/R) tan phi sin b
  //   - Xi (v_E/R) tan phi cos a sin b - Xi (v_N/R) tan phi sin a sin b + sigma K sin gamma = 0
  out.r4.add(xs * (r.alpha * sb + r.gamma));
  out.r4.add(-c.gyro.kappa * std::sin(c.x.delta) * std::cos(c.x.delta));
  out.r4.add((xs - Xi) * (vN * sa * cb + vE * ca * cb + U * sp * sb));
  out.r4.add(xs * U * cp * ca * cb);
  out.r4.add(-Xi * U * cp * cb);
  out.r4.add(xs * vE * tp * sb);
  out.r4.add(-Xi * vE * tp * ca * sb);
  out.r4.add(-Xi * vN * tp * sa * sb);
  out.r4.add(c.gains.sigma * K * std::sin(c.x.gamma));
  return out;
}

TEST(Equations15, ClosedLoopRatesSatisfyOneFive) {
  std::mt19937_64 rng(1965);
  for (int i = 0; i < 2000; ++i) {
    const Case c = random_case(rng, i);
    const Residuals15 res = residuals15(c, closed_loop_rates(c, c.x));
    expect_vanishes(res.r1, "(1.5) first", i);
    expect_vanishes(res.r2, "(1.5) second", i);
    expect_vanishes(res.r3, "(1.5) third", i);
    expect_vanishes(res.r4, "(1.5) fourth", i);
  }
}

// MODEL.md's misprint note: with the OCR's minus sign on the (H* - H)(...) term the second
// equation of (1.5) does not hold for the closed loop.
TEST(Equations15, OcrMinusSignInSecondEquationIsAMisprint) {
  std::mt19937_64 rng(1966);
  int checked = 0;
  for (int i = 0; i < 500; ++i) {
    const Case c = random_case(rng, i);
    const Residuals15 res = residuals15(c, closed_loop_rates(c, c.x));
    if (std::fabs(res.second_bracket_term) < 1e-6 * res.r2.scale) continue;  // term too small to tell
    ++checked;
    const double ocr_residual = res.r2.value - 2.0 * res.second_bracket_term;
    EXPECT_GT(std::fabs(ocr_residual), 1e3 * 1e-12 * res.r2.scale) << "case " << i;
  }
  EXPECT_GT(checked, 400);
}

GyroAngles unit_angles(int index, double value) {
  GyroAngles x;
  switch (index) {
    case 0: x.alpha = value; break;
    case 1: x.beta = value; break;
    case 2: x.gamma = value; break;
    default: x.delta = value; break;
  }
  return x;
}

// Central differences of the nonlinear closed loop at the equilibrium (1.6).
Eigen::Matrix4d closed_loop_jacobian(const Case& c, double h) {
  Eigen::Matrix4d j;
  for (int col = 0; col < 4; ++col) {
    const GyroAngles plus = unit_angles(col, h), minus = unit_angles(col, -h);
    const GyroRates fp = closed_loop_rates(c, plus), fm = closed_loop_rates(c, minus);
    j(0, col) = (fp.alpha - fm.alpha) / (2 * h);
    j(1, col) = (fp.beta - fm.beta) / (2 * h);
    j(2, col) = (fp.gamma - fm.gamma) / (2 * h);
    j(3, col) = (fp.delta - fm.delta) / (2 * h);
  }
  return j;
}

// Step h = 1e-5: the truncation error (h^2/6)|f'''| is ~1e-10 |A| (the third derivatives are
// of the size of the gains, K/H, K/Xi); the rounding error eps_mach |terms of f| / h is
// ~1e-16 * 1e-3 / 1e-5 = 1e-14 (the terms of f are at most (v/R) tan phi ~ 1e-3 rad/s). Both
// are below the tolerance 1e-9 |A| + 1e-12, which is far below the smallest entries a wrong
// sign would flip: U cos(85 deg) ~ 6e-6 1/s and (Xi/H)(v_N/R) ~ 1e-5 1/s at v_N = 60 m/s.
void expect_jacobian_matches(const Eigen::MatrixXd& numeric, const Eigen::MatrixXd& paper, const std::string& where) {
  for (int r = 0; r < paper.rows(); ++r) {
    for (int col = 0; col < paper.cols(); ++col) {
      EXPECT_NEAR(numeric(r, col), paper(r, col), 1e-9 * std::fabs(paper(r, col)) + 1e-12)
          << where << " entry (" << r << ", " << col << ")";
    }
  }
}

TEST(Equations17, JacobianOfClosedLoopAtEquilibriumIsOneSeven) {
  const double lats[] = {0.0, 30 * kDeg, -45 * kDeg, 60 * kDeg, 85 * kDeg, -85 * kDeg};
  const double speeds[][2] = {{0, 0}, {600, 0}, {0, 600}, {-600, 600}, {600, -600}, {-250, -60}, {60, 350}};
  GyroParams other;  // a second gyro with eps != 45 deg so that H != Xi
  other.B = 0.9;
  other.epsilon = 30 * kDeg;
  other.kappa = 0.004;
  for (const GyroParams& gyro : {section4_gyro(), other}) {
    for (double lat : lats) {
      for (const auto& v : speeds) {
        Case c;
        c.gyro = gyro;
        c.gains = section4_gains();
        c.lat = lat;
        c.vn = v[0];
        c.ve = v[1];
        const Eigen::Matrix4d a = model::variational_matrix(c.gyro, c.earth, c.gains, lat, c.vn, c.ve);
        expect_jacobian_matches(closed_loop_jacobian(c, 1e-5), a,
                                "lat " + std::to_string(lat / kDeg) + " vn " + std::to_string(v[0]) + " ve " +
                                    std::to_string(v[1]) + " eps " + std::to_string(gyro.epsilon / kDeg));
      }
    }
  }
}

config::Scenario single_rotor_scenario() {
  config::Scenario s;
  s.source = "test";
  s.gyrosphere.model = model::GyroModel::single_rotor;
  s.gyrosphere.params.B = 0.5;  // H = 2B = 1
  s.gyrosphere.params.epsilon = 0.0;
  s.gyrosphere.params.kappa = 0.0;
  s.correction.law = "single_rotor";
  s.correction.gains = section4_gains();
  return s;
}

TEST(Equations32, JacobianOfSingleRotorClosedLoopIsThreeTwo) {
  const config::Scenario s = single_rotor_scenario();
  const auto law = laws::make_law(s);
  const double lats[] = {0.0, 45 * kDeg, -70 * kDeg, 85 * kDeg};
  const double speeds[][2] = {{0, 0}, {600, 0}, {0, -600}, {-600, 600}, {80, 300}};
  for (double lat : lats) {
    for (const auto& v : speeds) {
      const double vn = v[0], ve = v[1];
      const double psi = std::atan2(ve, vn), speed = std::hypot(vn, ve);
      auto f = [&](double alpha, double beta) {
        const GyroAngles x{alpha, beta, 0.0, 0.0};
        const Torques m = law->torques(model::measure(x, psi), model::Instruments{speed, lat}, 0.0);
        return model::single_rotor_rates(s.gyrosphere.params, s.earth, x, lat, vn, ve, m);
      };
      const double h = 1e-5;
      Eigen::Matrix2d j;
      const GyroRates a_p = f(h, 0), a_m = f(-h, 0), b_p = f(0, h), b_m = f(0, -h);
      j << (a_p.alpha - a_m.alpha) / (2 * h), (b_p.alpha - b_m.alpha) / (2 * h), (a_p.beta - a_m.beta) / (2 * h),
          (b_p.beta - b_m.beta) / (2 * h);
      const Eigen::Matrix2d a =
          model::single_rotor_variational_matrix(s.gyrosphere.params, s.earth, s.correction.gains, lat, vn, ve);
      expect_jacobian_matches(j, a, "single rotor lat " + std::to_string(lat / kDeg) + " vn " +
                                        std::to_string(vn) + " ve " + std::to_string(ve));
    }
  }
}

// (1.6) at the level of (1.5): at alpha = beta = gamma = delta = 0 the closed-loop rates vanish
// whatever v_N, v_E and phi are at that instant, so zero solves (1.5) for any v(t), phi(t).
TEST(Equilibrium16, ClosedLoopRatesVanishAtZeroForAnyMotion) {
  std::mt19937_64 rng(16);
  for (int i = 0; i < 2000; ++i) {
    const Case c = random_case(rng, i);
    const GyroRates r = closed_loop_rates(c, GyroAngles{});
    // Every term of (1.5) at zero is a multiple of U or v/R (times tan phi at most).
    const double scale = (c.earth.rotation_rate + (std::fabs(c.vn) + std::fabs(c.ve)) / c.earth.radius) *
                         (1.0 + std::fabs(std::tan(c.lat))) * (1.0 + 1.0 / std::fabs(std::sin(c.gyro.epsilon)));
    for (double rate : {r.alpha, r.beta, r.gamma, r.delta}) EXPECT_LE(std::fabs(rate), 1e-14 * scale) << "case " << i;
  }
}

using SpeedCourse = std::function<std::array<double, 2>(double t)>;

// The closed loop through make_law / make_plant / advance from zero; returns the largest
// |angle| seen. phi advances with phi' = v_N/R, v_N held over each step as in the plant.
double run_from_equilibrium(const config::Scenario& s, double start_lat, double dt, double duration,
                            const SpeedCourse& motion, double* lat_travelled = nullptr) {
  const auto law = laws::make_law(s);
  const auto plant =
      model::make_plant(s.gyrosphere.model, s.gyrosphere.params, s.earth, GyroAngles{}, s.gyrosphere.solver);
  double lat = start_lat;
  double worst = 0.0;
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const std::array<double, 2> sc = motion(t);
    model::VehicleState v;
    v.lat = lat;
    v.speed = sc[0];
    v.course = sc[1];
    v.vn = sc[0] * std::cos(sc[1]);
    v.ve = sc[0] * std::sin(sc[1]);
    const Torques m = law->torques(model::measure(plant->state(), v.course), model::Instruments{v.speed, v.lat}, t);
    laws::check_finite(m, law->name(), t);
    plant->advance(v, m, dt);
    lat += v.vn / s.earth.radius * dt;
    const GyroAngles& x = plant->state();
    for (double angle : {x.alpha, x.beta, x.gamma, x.delta}) worst = std::max(worst, std::fabs(angle));
  }
  if (lat_travelled != nullptr) *lat_travelled = lat - start_lat;
  return worst;
}

config::Scenario section4_scenario(const std::string& law = "roitenberg1965") {
  config::Scenario s;
  s.source = "test";
  s.gyrosphere.params = section4_gyro();
  s.correction.gains = section4_gains();
  s.correction.law = law;
  return s;
}

// East-west flight keeps phi constant, so the law's phi (sampled) and the plant's phi agree
// exactly; speed (through zero, so the course flips) changes every step.
std::array<double, 2> east_west(double t) {
  const double signed_speed = 600.0 * std::sin(0.021 * t) + 37.0 * std::sin(1.3 * t);
  return {std::fabs(signed_speed), signed_speed >= 0 ? kPi / 2 : -kPi / 2};
}

TEST(Equilibrium16, PlantStaysAtZeroUnderVaryingEastWestMotion) {
  for (double lat : {60 * kDeg, -20 * kDeg, 84 * kDeg}) {
    EXPECT_LT(run_from_equilibrium(section4_scenario(), lat, 0.1, 600.0, east_west), 1e-12) << "two rotor, lat " << lat;
    EXPECT_LT(run_from_equilibrium(single_rotor_scenario(), lat, 0.1, 600.0, east_west), 1e-12)
        << "single rotor, lat " << lat;
  }
}

// Speed and course changing every step, with a northward component, up to 600 m/s.
std::array<double, 2> wandering(double t) {
  return {300.0 + 290.0 * std::sin(0.013 * t) + 10.0 * std::sin(2.1 * t), 0.9 * std::sin(0.05 * t) + 0.3 * std::sin(1.7 * t)};
}

// With v_N != 0 the law sees phi(t_k) while the plant's phi moves on within the step: the hold
// leaves an O(dt) residue (forcing ~ U (v_N/R) dt/2 in alpha' and gamma'), not a drift.
// A wrong sign in any speed term of (1.2)-(1.3) would instead drive the angles at ~v/R
// ~ 1e-4 rad/s, i.e. to ~1e-2 rad in this run.
TEST(Equilibrium16, LatitudeHoldLeavesOnlyAFirstOrderResidueUnderAnyMotion) {
  for (const config::Scenario& s : {section4_scenario(), single_rotor_scenario()}) {
    for (double lat : {60 * kDeg, -20 * kDeg}) {
      double travelled = 0.0;
      const double coarse = run_from_equilibrium(s, lat, 0.1, 600.0, wandering, &travelled);
      const double fine = run_from_equilibrium(s, lat, 0.05, 600.0, wandering);
      EXPECT_GT(std::fabs(travelled), 0.02);  // the vehicle really changed latitude
      EXPECT_LT(coarse, 1e-6) << "lat " << lat;
      EXPECT_GT(coarse, 1e-12) << "lat " << lat;  // the residue exists, and so does the ratio below
      EXPECT_NEAR(coarse / fine, 2.0, 0.2) << "lat " << lat << " coarse " << coarse << " fine " << fine;
    }
  }
}

// The trajectory of plant + law sampled every second.
std::vector<Eigen::Vector4d> run_small_error(const Eigen::Vector4d& x0, double ve, double lat, double dt,
                                             double duration) {
  const config::Scenario s = section4_scenario();
  const auto law = laws::make_law(s);
  const auto plant = model::make_plant(model::GyroModel::two_rotor, s.gyrosphere.params, s.earth,
                                       GyroAngles{x0(0), x0(1), x0(2), x0(3)}, s.gyrosphere.solver);
  model::VehicleState v;
  v.lat = lat;
  v.ve = ve;
  v.speed = std::fabs(ve);
  v.course = ve >= 0 ? kPi / 2 : -kPi / 2;
  const int per_second = static_cast<int>(std::lround(1.0 / dt));
  std::vector<Eigen::Vector4d> samples{x0};
  for (int k = 1; k <= static_cast<int>(std::lround(duration / dt)); ++k) {
    const Torques m = law->torques(model::measure(plant->state(), v.course), model::Instruments{v.speed, lat}, 0);
    plant->advance(v, m, dt);
    if (k % per_second == 0) {
      const GyroAngles& x = plant->state();
      samples.emplace_back(x.alpha, x.beta, x.gamma, x.delta);
    }
  }
  return samples;
}

// Small initial errors of the nonlinear plant + law evolve as the modal solution
// x(t) = V exp(Lambda t) V^-1 x0 built from the frozen-time eigenvalues of (1.7) (v_N = 0
// keeps phi and so A constant). The torque hold shifts the plant by O(dt); two step sizes
// and Richardson extrapolation remove that, leaving the nonlinearity, O(|x|) ~ 1e-6 relative.
void expect_modal_evolution(double ve) {
  const double lat = 60 * kDeg;
  const Eigen::Matrix4d a =
      model::variational_matrix(section4_gyro(), EarthParams{}, section4_gains(), lat, 0.0, ve);
  const Eigen::EigenSolver<Eigen::Matrix4d> eig(a);
  for (int i = 0; i < 4; ++i) ASSERT_LT(eig.eigenvalues()(i).real(), 0.0);  // section 4: stable
  const Eigen::Vector4d x0(2e-8, -1e-8, 3e-8, 2e-8);
  const Eigen::Vector4cd z0 = eig.eigenvectors().inverse() * x0.cast<std::complex<double>>();
  const double duration = 600.0;  // the slow pair (Re ~ -0.009) decays by ~1/200
  const auto coarse = run_small_error(x0, ve, lat, 0.01, duration);
  const auto fine = run_small_error(x0, ve, lat, 0.005, duration);
  double peak = 0.0, gap_coarse = 0.0, gap_fine = 0.0, gap_extrapolated = 0.0;
  for (std::size_t k = 0; k < coarse.size(); ++k) {
    Eigen::Vector4cd z = z0;
    for (int i = 0; i < 4; ++i) z(i) *= std::exp(eig.eigenvalues()(i) * static_cast<double>(k));
    const Eigen::Vector4d modal = (eig.eigenvectors() * z).real();
    peak = std::max(peak, modal.cwiseAbs().maxCoeff());
    gap_coarse = std::max(gap_coarse, (coarse[k] - modal).cwiseAbs().maxCoeff());
    gap_fine = std::max(gap_fine, (fine[k] - modal).cwiseAbs().maxCoeff());
    gap_extrapolated = std::max(gap_extrapolated, (2.0 * fine[k] - coarse[k] - modal).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(gap_coarse, 1e-3 * peak) << "ve " << ve;
  EXPECT_NEAR(gap_coarse / gap_fine, 2.0, 0.2) << "ve " << ve;  // the gap is the first-order hold error
  EXPECT_LT(gap_extrapolated, 1e-5 * peak) << "ve " << ve << " peak " << peak;
}

TEST(Eigenvalues17, SmallErrorsEvolveAsTheFrozenModesPredictAtRest) { expect_modal_evolution(0.0); }
TEST(Eigenvalues17, SmallErrorsEvolveAsTheFrozenModesPredictFlyingEast) { expect_modal_evolution(300.0); }
TEST(Eigenvalues17, SmallErrorsEvolveAsTheFrozenModesPredictFlyingWest) { expect_modal_evolution(-600.0); }

// MODEL.md "A fair baseline": the law with v = 0 settles at about the classical speed
// deviation alpha = atan(v_N / (R U cos phi + v_E)). That value balances the first equation
// of (1.1) without the law's mu K sin(beta); the test bounds the difference by that term.
TEST(Baseline, SpeedUncorrectedSettlesAtClassicalDeviation) {
  const config::Scenario s = section4_scenario("speed_uncorrected");
  const auto law = laws::make_law(s);
  const double lat = 50 * kDeg;
  const double U = s.earth.rotation_rate, R = s.earth.radius;
  for (const auto& v : {std::array<double, 2>{200, 0}, {-150, 100}, {100, -200}, {400, 30}}) {
    const double vn = v[0], ve = v[1], psi = std::atan2(ve, vn), speed = std::hypot(vn, ve);
    auto f = [&](const Eigen::Vector4d& x) {
      const GyroAngles g{x(0), x(1), x(2), x(3)};
      const Torques m = law->torques(model::measure(g, psi), model::Instruments{speed, lat}, 0);
      const GyroRates r = model::two_rotor_rates(s.gyrosphere.params, s.earth, g, lat, vn, ve, m);
      return Eigen::Vector4d(r.alpha, r.beta, r.gamma, r.delta);
    };
    // Newton on the frozen-time steady state.
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    for (int it = 0; it < 30; ++it) {
      Eigen::Matrix4d j;
      for (int col = 0; col < 4; ++col) {
        Eigen::Vector4d h = Eigen::Vector4d::Zero();
        h(col) = 1e-7;
        j.col(col) = (f(x + h) - f(x - h)) / 2e-7;
      }
      x -= j.partialPivLu().solve(f(x));
    }
    ASSERT_LT(f(x).cwiseAbs().maxCoeff(), 1e-16);
    const double classical = std::atan(vn / (R * U * std::cos(lat) + ve));
    // First equation at rest: H* (u1 cos a + u2 sin a) cos b = -mu K sin b, so alpha leaves
    // the classical angle by about mu K tan(b) / (H* |(u1, u2)|).
    const double h_star = 2 * s.gyrosphere.params.B * std::cos(s.gyrosphere.params.epsilon - x(3));
    const double u_horizontal = std::hypot(vn / R, U * std::cos(lat) + ve / R);
    const double shift = s.correction.gains.mu * s.correction.gains.K * std::fabs(std::tan(x(1))) / (h_star * u_horizontal);
    EXPECT_NEAR(x(0), classical, 1.5 * shift + 1e-9) << "vn " << vn << " ve " << ve;
    EXPECT_LT(shift, 0.05 * std::fabs(classical));  // the bound is tight compared with the deviation
    EXPECT_GT(std::fabs(x(0)), 0.05);               // a real deviation, not zero
  }
}

}  // namespace
