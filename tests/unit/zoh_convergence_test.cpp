// Sampled-data semantics: the co-simulation holds the torques computed from the
// measurements at t_k over [t_k, t_k + dt). As dt shrinks, alpha(t) must approach the
// continuous closed loop (the law evaluated inside the plant's ODE) at the first-order
// rate a zero-order hold predicts: halving dt halves the error.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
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

std::string scenario_text(double dt) {
  std::ostringstream s;
  s << "name: zoh\n"
       "gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,\n"
       "             initial: {alpha_deg: 1.0, beta_deg: 0.2, gamma_deg: 0.1, delta_deg: 0.1}}\n"
       "correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}\n"
       "vehicle: {start: {lat_deg: 50, lon_deg: 0},\n"
       "          legs: [{duration: 40, speed: 250, course_deg: 30}, {duration: 40, speed: 500, course_deg: 300}]}\n"
       "cosim: {dt: "
    << dt << ", duration: 80}\n";
  return s.str();
}

// alpha at every 0.4 s from the run directory's truth.csv.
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
    std::getline(row, cell, ',');
    std::getline(row, cell, ',');
    std::getline(row, cell, ',');
    out.push_back(std::strtod(cell.c_str(), nullptr));
  }
  return out;
}

// The continuous closed loop: (1.1) with (1.2)-(1.3) evaluated at the current state,
// the instruments exact; classical RK4 with a step far below the smallest dt.
std::vector<double> continuous_alpha_every_0p4(const config::Scenario& sc) {
  const auto c = laws::roitenberg_constants(sc.gyrosphere.params, sc.correction.gains, sc.earth);
  using State = std::array<double, 5>;  // alpha, beta, gamma, delta, phi
  const auto rhs = [&](const State& y, double vn, double ve, double speed, double course) {
    const model::GyroAngles x{y[0], y[1], y[2], y[3]};
    const auto m = laws::roitenberg1965(c, model::measure(x, course), speed, y[4]);
    const auto r = model::two_rotor_rates(sc.gyrosphere.params, sc.earth, x, y[4], vn, ve, m);
    return State{r.alpha, r.beta, r.gamma, r.delta, vn / sc.earth.radius};
  };
  State y{sc.gyrosphere.initial.alpha, sc.gyrosphere.initial.beta, sc.gyrosphere.initial.gamma,
          sc.gyrosphere.initial.delta, sc.vehicle.start_lat};
  const double h = 0.4 / 64;
  std::vector<double> out{y[0]};
  double t = 0.0;
  for (const auto& leg : sc.vehicle.legs) {
    const double vn = leg.speed * std::cos(leg.course), ve = leg.speed * std::sin(leg.course);
    const long n = std::lround(leg.duration / h);
    for (long i = 1; i <= n; ++i) {
      auto add = [](const State& a, const State& b, double f) {
        State r;
        for (int j = 0; j < 5; ++j) r[j] = a[j] + f * b[j];
        return r;
      };
      const State k1 = rhs(y, vn, ve, leg.speed, leg.course);
      const State k2 = rhs(add(y, k1, h / 2), vn, ve, leg.speed, leg.course);
      const State k3 = rhs(add(y, k2, h / 2), vn, ve, leg.speed, leg.course);
      const State k4 = rhs(add(y, k3, h), vn, ve, leg.speed, leg.course);
      for (int j = 0; j < 5; ++j) y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
      t += h;
      if (i % 64 == 0) out.push_back(y[0]);
    }
  }
  return out;
}

}  // namespace

TEST(ZeroOrderHold, AlphaConvergesAtFirstOrderToTheContinuousLoop) {
  const fs::path base = fs::temp_directory_path() / ("gyrocosim-zoh-" + std::to_string(::getpid()));
  const std::vector<double> reference = continuous_alpha_every_0p4(config::parse_scenario(scenario_text(0.1), "zoh"));
  std::vector<double> errors;
  std::vector<std::vector<double>> alphas;
  for (const double dt : {0.4, 0.2, 0.1, 0.05}) {
    const auto sc = config::parse_scenario(scenario_text(dt), "zoh");
    const fs::path dir = base / std::to_string(dt);
    sim::run_local(sc, dir.string());
    const auto alpha = alpha_every_0p4(dir, dt);
    ASSERT_EQ(alpha.size(), reference.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < alpha.size(); ++i) worst = std::max(worst, std::fabs(alpha[i] - reference[i]));
    errors.push_back(worst);
    alphas.push_back(alpha);
  }
  fs::remove_all(base);
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    const double ratio = errors[i] / errors[i + 1];
    EXPECT_GT(ratio, 1.8) << "dt step " << i << ": errors " << errors[i] << " -> " << errors[i + 1];
    EXPECT_LT(ratio, 2.2) << "dt step " << i << ": errors " << errors[i] << " -> " << errors[i + 1];
  }
  // The limit is the continuous loop itself: Richardson extrapolation of the two finest
  // runs (2 a_0.05 - a_0.1) removes the O(dt) term and must land far closer to it.
  double extrapolated = 0.0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    extrapolated = std::max(extrapolated, std::fabs(2 * alphas[3][i] - alphas[2][i] - reference[i]));
  }
  EXPECT_LT(extrapolated, 0.02 * errors.back()) << "extrapolated error " << extrapolated;
  std::printf("max |alpha - alpha_continuous| for dt = 0.4, 0.2, 0.1, 0.05 s: %.3e %.3e %.3e %.3e rad\n", errors[0],
              errors[1], errors[2], errors[3]);
}
