// (1.6): alpha = beta = gamma = delta = 0 solves the closed loop (1.5) for ANY v_N(t), v_E(t),
// phi(t). Here the law (1.2)-(1.3) is evaluated inside the ODE (the continuous loop of the
// paper), phi is integrated alongside with phi' = v_N/R, and v(t) varies all the time.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "gyrocosim/laws/roitenberg1965.hpp"
#include "gyrocosim/model/gyrosphere.hpp"

using namespace gyrocosim;

namespace {
using State = std::array<double, 5>;  // alpha, beta, gamma, delta, phi

struct Loop {
  model::GyroParams gyro;  // the section-4 example
  model::EarthParams earth;
  laws::RoitenbergConstants law = laws::roitenberg_constants(gyro, model::LawGains{}, earth);

  // An arbitrary motion: speed and course both change continuously.
  static double speed(double t) { return 320.0 + 280.0 * std::sin(0.013 * t); }
  static double course(double t) { return 0.9 * t / 60.0 + 0.5 * std::sin(0.05 * t); }

  State rates(const State& y, double t) const {
    const double v = speed(t), psi = course(t);
    const double vn = v * std::cos(psi), ve = v * std::sin(psi);
    const model::GyroAngles x{y[0], y[1], y[2], y[3]};
    const auto m = laws::roitenberg1965(law, model::measure(x, psi), v, y[4]);
    const auto r = model::two_rotor_rates(gyro, earth, x, y[4], vn, ve, m);
    return {r.alpha, r.beta, r.gamma, r.delta, vn / earth.radius};
  }
};

State step_rk4(const Loop& loop, const State& y, double t, double h) {
  const auto add = [](const State& a, const State& b, double f) {
    State r;
    for (int i = 0; i < 5; ++i) r[i] = a[i] + f * b[i];
    return r;
  };
  const State k1 = loop.rates(y, t);
  const State k2 = loop.rates(add(y, k1, h / 2), t + h / 2);
  const State k3 = loop.rates(add(y, k2, h / 2), t + h / 2);
  const State k4 = loop.rates(add(y, k3, h), t + h);
  State out = y;
  for (int i = 0; i < 5; ++i) out[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return out;
}
}  // namespace

TEST(Equilibrium16, ContinuousClosedLoopStaysAtZeroUnderAnyMotion) {
  const Loop loop;
  State y{0, 0, 0, 0, 50.0 * M_PI / 180};
  double worst = 0.0, lat_min = y[4], lat_max = y[4];
  const double h = 0.01;
  for (int i = 0; i < 360000; ++i) {  // one hour
    y = step_rk4(loop, y, i * h, h);
    for (int j = 0; j < 4; ++j) worst = std::max(worst, std::fabs(y[j]));
    lat_min = std::min(lat_min, y[4]);
    lat_max = std::max(lat_max, y[4]);
  }
  EXPECT_GT(lat_max - lat_min, 0.01);  // the latitude really moved (v_N is not zero)
  EXPECT_LT(worst, 1e-12);
}

TEST(Equilibrium16, ContinuousClosedLoopLeavesZeroWithoutTheSpeedCorrection) {
  // Control: the same loop without the speed correction (v = 0 in the law) leaves the
  // equilibrium at once, so the test above can fail.
  Loop loop;
  State y{0, 0, 0, 0, 50.0 * M_PI / 180};
  const double h = 0.01;
  double worst = 0.0;
  for (int i = 0; i < 6000; ++i) {
    const double t = i * h;
    const auto rates = [&](const State& s, double tt) {
      const double v = Loop::speed(tt), psi = Loop::course(tt);
      const model::GyroAngles x{s[0], s[1], s[2], s[3]};
      const auto m = laws::roitenberg1965(loop.law, model::measure(x, psi), 0.0, s[4]);
      const auto r = model::two_rotor_rates(loop.gyro, loop.earth, x, s[4], v * std::cos(psi), v * std::sin(psi), m);
      return State{r.alpha, r.beta, r.gamma, r.delta, v * std::cos(psi) / loop.earth.radius};
    };
    const State k = rates(y, t);
    for (int j = 0; j < 5; ++j) y[j] += h * k[j];
    worst = std::max(worst, std::fabs(y[0]));
  }
  EXPECT_GT(worst, 1e-4);
}
