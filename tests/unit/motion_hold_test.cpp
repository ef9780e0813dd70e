// The plant's hold of the vehicle's motion on a manoeuvring flight. Over [t_k, t_k + dt) the
// plant holds v_N(t_k), v_E(t_k) (a zero-order hold, the Vehicle sample of step k unchanged)
// and integrates the latitude from phi(t_k) with them; the correction computer holds its
// torques too. As dt shrinks, alpha must approach the continuous closed loop flying the
// continuous motion at first order: halving dt halves the error, both for the co-simulation
// and for the motion's hold alone (the continuous law with the motion held, integrated here).
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/laws/roitenberg1965.hpp"
#include "gyrocosim/model/gyrosphere.hpp"
#include "gyrocosim/sim/local_run.hpp"

namespace fs = std::filesystem;
using namespace gyrocosim;

namespace {

constexpr double kDeg = M_PI / 180.0;

std::string scenario_text(double dt) {
  std::ostringstream s;
  s << "name: hold\n"
       "gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,\n"
       "             initial: {alpha_deg: 1.0, beta_deg: 0.2, gamma_deg: 0.1, delta_deg: 0.1}}\n"
       "correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}\n"
       "vehicle: {start: {lat_deg: 50, lon_deg: 0},\n"
       "          legs: [{duration: 40, speed: 250, course_deg: 30, turn_rate_deg_s: 3, acceleration: 2},\n"
       "                 {duration: 40, turn_rate_deg_s: -2, acceleration: -1}]}\n"
       "cosim: {dt: "
    << dt << ", duration: 80}\n";
  return s.str();
}

// The scenario's motion, written out independently: v = v0 + a tau, psi = psi0 + w tau.
struct Motion {
  double vn, ve, speed, course;
};
Motion motion(double t) {
  struct Leg {
    double t0, v0, c0, a, w;
  };
  const Leg legs[] = {{0, 250, 30 * kDeg, 2, 3 * kDeg}, {40, 330, 150 * kDeg, -1, -2 * kDeg}};
  const Leg& l = t < 40 ? legs[0] : legs[1];
  const double tau = t - l.t0, v = l.v0 + l.a * tau, c = l.c0 + l.w * tau;
  return {v * std::cos(c), v * std::sin(c), v, c};
}

std::vector<double> alpha_every_0p4(const fs::path& dir, double dt) {
  std::ifstream in(dir / "truth.csv");
  std::string line;
  std::getline(in, line);
  const long stride = std::lround(0.4 / dt);
  std::vector<double> out;
  for (long k = 0; std::getline(in, line); ++k) {
    if (k % stride != 0) continue;
    std::stringstream row(line);
    std::string cell;
    for (int c = 0; c < 3; ++c) std::getline(row, cell, ',');
    out.push_back(std::strtod(cell.c_str(), nullptr));
  }
  return out;
}

// The continuous law (1.2)-(1.3) in the loop with (1.1), RK4 at h = 0.4/64 s. hold_dt = 0: the
// motion continuous. hold_dt > 0: as the plant sees it, v_N, v_E, v and psi of t_k held over
// each [t_k, t_k + hold_dt) and phi integrated from the true phi(t_k) with the held v_N.
std::vector<double> loop_alpha_every_0p4(const config::Scenario& sc, double hold_dt) {
  const auto c = laws::roitenberg_constants(sc.gyrosphere.params, sc.correction.gains, sc.earth);
  const double R = sc.earth.radius;
  using State = std::array<double, 6>;  // alpha, beta, gamma, delta, phi (the plant's), phi (true)
  Motion held{};
  const auto rhs = [&](const State& y, double t) {
    const Motion m = hold_dt > 0 ? held : motion(t);
    const model::GyroAngles x{y[0], y[1], y[2], y[3]};
    const auto tq = laws::roitenberg1965(c, model::measure(x, m.course), m.speed, y[4]);
    const auto r = model::two_rotor_rates(sc.gyrosphere.params, sc.earth, x, y[4], m.vn, m.ve, tq);
    return State{r.alpha, r.beta, r.gamma, r.delta, m.vn / R, motion(t).vn / R};
  };
  const auto add = [](const State& a, const State& b, double f) {
    State r;
    for (int j = 0; j < 6; ++j) r[j] = a[j] + f * b[j];
    return r;
  };
  State y{sc.gyrosphere.initial.alpha, sc.gyrosphere.initial.beta, sc.gyrosphere.initial.gamma,
          sc.gyrosphere.initial.delta, sc.vehicle.start_lat, sc.vehicle.start_lat};
  const double h = 0.4 / 64;
  const long per_hold = hold_dt > 0 ? std::lround(hold_dt / h) : 1;
  std::vector<double> out{y[0]};
  for (long i = 0; i < std::lround(80 / h); ++i) {
    const double t = static_cast<double>(i) * h;
    if (i % per_hold == 0) {
      held = motion(t);
      y[4] = y[5];
    }
    const State k1 = rhs(y, t);
    const State k2 = rhs(add(y, k1, h / 2), t + h / 2);
    const State k3 = rhs(add(y, k2, h / 2), t + h / 2);
    const State k4 = rhs(add(y, k3, h), t + h);
    for (int j = 0; j < 6; ++j) y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    if ((i + 1) % 64 == 0) out.push_back(y[0]);
  }
  return out;
}

double worst(const std::vector<double>& a, const std::vector<double>& b) {
  double w = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) w = std::max(w, std::fabs(a[i] - b[i]));
  return w;
}

void expect_first_order(const std::vector<double>& errors, const char* what) {
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    const double ratio = errors[i] / errors[i + 1];
    EXPECT_GT(ratio, 1.8) << what << ", dt step " << i << ": errors " << errors[i] << " -> " << errors[i + 1];
    EXPECT_LT(ratio, 2.2) << what << ", dt step " << i << ": errors " << errors[i] << " -> " << errors[i + 1];
  }
  std::printf("%s: max |alpha - alpha_continuous| for dt = 0.4, 0.2, 0.1, 0.05 s: %.3e %.3e %.3e %.3e rad"
              " (ratios %.3f %.3f %.3f)\n",
              what, errors[0], errors[1], errors[2], errors[3], errors[0] / errors[1], errors[1] / errors[2],
              errors[2] / errors[3]);
}

}  // namespace

TEST(MotionHold, AlphaConvergesAtFirstOrderToTheContinuousMotion) {
  const fs::path base = fs::temp_directory_path() / ("gyrocosim-hold-" + std::to_string(::getpid()));
  const auto sc01 = config::parse_scenario(scenario_text(0.1), "hold");
  // The legs as the scenario resolves them are the ones motion() writes out.
  ASSERT_DOUBLE_EQ(sc01.vehicle.legs[1].speed, 330.0);
  ASSERT_NEAR(sc01.vehicle.legs[1].course, 150 * kDeg, 1e-14);
  const std::vector<double> reference = loop_alpha_every_0p4(sc01, 0.0);
  std::vector<double> cosim_errors, hold_errors;
  for (const double dt : {0.4, 0.2, 0.1, 0.05}) {
    const auto sc = config::parse_scenario(scenario_text(dt), "hold");
    const fs::path dir = base / std::to_string(dt);
    sim::run_local(sc, dir.string());
    const auto alpha = alpha_every_0p4(dir, dt);
    ASSERT_EQ(alpha.size(), reference.size());
    cosim_errors.push_back(worst(alpha, reference));
    hold_errors.push_back(worst(loop_alpha_every_0p4(sc, dt), reference));
  }
  fs::remove_all(base);
  expect_first_order(cosim_errors, "co-simulation (torques and motion held)");
  expect_first_order(hold_errors, "continuous law, motion held");
}
