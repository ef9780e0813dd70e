// Ties the model and the law to the paper's equations (1.1)-(1.7) and (3.2), written out
// again here from MODEL.md, independently of the code under test.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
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

// h = 1e-5: the truncation error h^2/6 |f'''| is below 1e-10 * (largest gain ~ K/Xi ~ 5) and
// the rounding error eps |f| / h is below 1e-15 * 10 / 1e-5 = 1e-9... for the largest terms;
// both stay under the tolerance 1e-9 |A| + 1e-12, while the smallest entries that a wrong sign
// would flip are U cos(85 deg) ~ 6e-6 and (Xi/H)(v_N/R) ~ 1e-5 at v_N = 60 m/s.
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

// A vehicle whose speed and course change every step.
struct Motion {
  double speed, course;
};
Motion wandering(int k, double dt) {
  const double t = k * dt;
  return Motion{300.0 + 290.0 * std::sin(0.013 * t), 0.7 * std::sin(0.05 * t) + 0.002 * k};
}

// (1.6): started at the equilibrium, the closed loop stays there for any v(t).
void expect_equilibrium_holds(const config::Scenario& s, double start_lat) {
  const auto law = laws::make_law(s);
  const auto plant =
      model::make_plant(s.gyrosphere.model, s.gyrosphere.params, s.earth, GyroAngles{}, s.gyrosphere.solver);
  const double dt = 0.1;
  double lat = start_lat;
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const Motion mv = wandering(k, dt);
    model::VehicleState v;
    v.lat = lat;
    v.speed = mv.speed;
    v.course = mv.course;
    v.vn = mv.speed * std::cos(mv.course);
    v.ve = mv.speed * std::sin(mv.course);
    const Torques m = law->torques(model::measure(plant->state(), v.course), model::Instruments{v.speed, v.lat}, k * dt);
    laws::check_finite(m, law->name(), k * dt);
    plant->advance(v, m, dt);
    lat += v.vn / s.earth.radius * dt;  // phi' = v_N/R with v_N held over the step
    const GyroAngles& x = plant->state();
    for (double angle : {x.alpha, x.beta, x.gamma, x.delta}) worst = std::max(worst, std::fabs(angle));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(std::fabs(lat - start_lat), 0.01);  // the vehicle really moved in latitude
}

TEST(Equilibrium16, TwoRotorStaysAtZeroUnderAnyMotion) {
  config::Scenario s;
  s.source = "test";
  s.gyrosphere.params = section4_gyro();
  s.correction.gains = section4_gains();
  for (double lat : {60 * kDeg, -20 * kDeg, 80 * kDeg}) expect_equilibrium_holds(s, lat);
}

TEST(Equilibrium16, SingleRotorStaysAtZeroUnderAnyMotion) {
  for (double lat : {60 * kDeg, -20 * kDeg}) expect_equilibrium_holds(single_rotor_scenario(), lat);
}

// Modal solution of x' = A x: x(t) = V exp(Lambda t) V^-1 x0.
Eigen::Vector4d modal_solution(const Eigen::EigenSolver<Eigen::Matrix4d>& eig, const Eigen::Vector4cd& z0, double t) {
  Eigen::Vector4cd z = z0;
  for (int i = 0; i < 4; ++i) z(i) *= std::exp(eig.eigenvalues()(i) * t);
  return (eig.eigenvectors() * z).real();
}

// Small initial errors of the nonlinear plant + law decay as the frozen-time eigenvalues
// of (1.7) predict. Constant motion with v_N = 0 keeps phi, hence A, constant.
void expect_decay_as_predicted(double ve) {
  const GyroParams gyro = section4_gyro();
  const LawGains gains = section4_gains();
  const EarthParams earth;
  const double lat = 60 * kDeg;
  const Eigen::Matrix4d a = model::variational_matrix(gyro, earth, gains, lat, 0.0, ve);
  const Eigen::EigenSolver<Eigen::Matrix4d> eig(a);
  const Eigen::Matrix4cd w = eig.eigenvectors().inverse();  // rows: modal coordinates

  config::Scenario s;
  s.source = "test";
  s.gyrosphere.params = gyro;
  s.correction.gains = gains;
  const auto law = laws::make_law(s);
  const Eigen::Vector4d x0(2e-5, -1e-5, 3e-5, 2e-5);
  const auto plant = model::make_plant(model::GyroModel::two_rotor, gyro, earth, GyroAngles{x0(0), x0(1), x0(2), x0(3)},
                                       model::SolverConfig{});
  const Eigen::Vector4cd z0 = w * x0.cast<std::complex<double>>();

  // The torques are held over each step; at dt = 0.01 s the hold shifts the closed-loop
  // rates by O(dt K/H) relative ~ 4%% of ... kept small by the short step (see tolerance).
  const double dt = 0.01;
  const int steps = 60000;  // 600 s: the slow pair decays by exp(-0.009 * 600) ~ 1/200
  model::VehicleState v;
  v.lat = lat;
  v.ve = ve;
  v.speed = std::fabs(ve);
  v.course = ve >= 0 ? kPi / 2 : -kPi / 2;
  std::vector<double> times;
  std::vector<Eigen::Vector4cd> modal;
  double worst_gap = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const Torques m = law->torques(model::measure(plant->state(), v.course), model::Instruments{v.speed, lat}, 0);
    plant->advance(v, m, dt);
    const GyroAngles& x = plant->state();
    const Eigen::Vector4d xv(x.alpha, x.beta, x.gamma, x.delta);
    const double t = k * dt;
    worst_gap = std::max(worst_gap, (xv - modal_solution(eig, z0, t)).cwiseAbs().maxCoeff());
    if (k % 100 == 0) {
      times.push_back(t);
      modal.push_back(w * xv.cast<std::complex<double>>());
    }
  }
  // The whole trajectory follows the modal solution of (1.7).
  EXPECT_LT(worst_gap, 1e-3 * x0.cwiseAbs().maxCoeff()) << "ve " << ve;

  // Least-squares slope of log|z_i| (decay rate) and of the unwrapped arg z_i (frequency).
  for (int i = 0; i < 4; ++i) {
    const std::complex<double> lambda = eig.eigenvalues()(i);
    double st = 0, sl = 0, sa = 0, stt = 0, stl = 0, sta = 0, phase = std::arg(modal.front()(i)), prev = phase;
    const double n = static_cast<double>(times.size());
    for (std::size_t k = 0; k < times.size(); ++k) {
      const double t = times[k];
      const double arg = std::arg(modal[k](i));
      double d = arg - prev;
      while (d > kPi) d -= 2 * kPi;
      while (d < -kPi) d += 2 * kPi;
      phase = k == 0 ? arg : phase + d;
      prev = arg;
      const double l = std::log(std::abs(modal[k](i)));
      st += t;
      stt += t * t;
      sl += l;
      stl += t * l;
      sa += phase;
      sta += t * phase;
    }
    const double decay = (n * stl - st * sl) / (n * stt - st * st);
    const double frequency = (n * sta - st * sa) / (n * stt - st * st);
    EXPECT_NEAR(decay, lambda.real(), 2e-3 * std::abs(lambda)) << "mode " << i << " lambda " << lambda << " ve " << ve;
    EXPECT_NEAR(frequency, lambda.imag(), 2e-3 * std::abs(lambda)) << "mode " << i << " lambda " << lambda << " ve " << ve;
  }
}

TEST(Eigenvalues17, SmallErrorsDecayAtFrozenEigenvalueRatesAtRest) { expect_decay_as_predicted(0.0); }
TEST(Eigenvalues17, SmallErrorsDecayAtFrozenEigenvalueRatesFlyingEast) { expect_decay_as_predicted(300.0); }

// MODEL.md "A fair baseline": the law with v = 0 settles at the classical speed deviation
// alpha ~ atan(v_N / (R U cos phi + v_E)).
TEST(Baseline, SpeedUncorrectedSettlesAtClassicalDeviation) {
  config::Scenario s;
  s.source = "test";
  s.gyrosphere.params = section4_gyro();
  s.correction.gains = section4_gains();
  s.correction.law = "speed_uncorrected";
  const auto law = laws::make_law(s);
  const double lat = 50 * kDeg;
  for (const auto& v : {std::array<double, 2>{200, 0}, {-150, 100}, {100, -200}}) {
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
    ASSERT_LT(f(x).cwiseAbs().maxCoeff(), 1e-15);
    const double classical = std::atan(vn / (s.earth.radius * s.earth.rotation_rate * std::cos(lat) + ve));
    // mu K sin(beta) in M_zeta shifts the balance u1 cos a + u2 sin a = 0 by about mu relative.
    EXPECT_NEAR(x(0), classical, 2 * s.correction.gains.mu * std::fabs(classical)) << "vn " << vn << " ve " << ve;
    EXPECT_GT(std::fabs(x(0)), 0.05);  // a real deviation, not zero
  }
}

}  // namespace
