// The correction laws in closed loop (single-process runner, no DDS), against the paper:
// the corrected law has no speed deviation (1.6); the speed-uncorrected one shows the classical
// deviation; a speed-log bias gives the steady error that (1.7) predicts.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/laws/roitenberg1965.hpp"
#include "gyrocosim/model/variational.hpp"
#include "gyrocosim/sim/local_run.hpp"

namespace fs = std::filesystem;
using namespace gyrocosim;

namespace {

struct Row {
  double t, alpha, lat, vn, ve;
};

struct RunRows {
  std::vector<Row> rows;
};

std::vector<std::vector<double>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> out;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) r.push_back(std::strtod(cell.c_str(), nullptr));
    out.push_back(r);
  }
  return out;
}

RunRows run(const config::Scenario& sc) {
  const fs::path dir = fs::temp_directory_path() / ("gyrocosim-laws-" + std::to_string(::getpid()));
  sim::run_local(sc, dir.string());
  const auto truth = read_csv(dir / "truth.csv");
  const auto vehicle = read_csv(dir / "vehicle.csv");
  fs::remove_all(dir);
  RunRows r;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    r.rows.push_back({truth[i][1], truth[i][2], vehicle[i][2], vehicle[i][4], vehicle[i][5]});
  }
  return r;
}

config::Scenario load(const char* name) {
  return config::load_scenario(std::string(GYROCOSIM_SOURCE_DIR) + "/deploy/scenarios/" + name);
}

// Classical speed deviation: the uncorrected compass settles on the horizontal rotation of the
// geographic frame (u1, u2) instead of north: alpha = atan(v_N / (R U cos(phi) + v_E)).
double classical_deviation(const config::Scenario& sc, const Row& r) {
  return std::atan(r.vn / (sc.earth.radius * sc.earth.rotation_rate * std::cos(r.lat) + r.ve));
}

}  // namespace

config::Scenario with_dt(config::Scenario sc, double dt) {
  sc.cosim.dt = dt;
  sc.cosim.dt_ns = std::llround(dt * 1e9);
  sc.cosim.steps = std::llround(sc.cosim.duration / dt);
  return sc;
}

double max_abs_alpha(const RunRows& r) {
  double worst = 0.0;
  for (const auto& row : r.rows) worst = std::max(worst, std::fabs(row.alpha));
  return worst;
}

TEST(CorrectedLaw, NoSpeedDeviationOnAnAircraftFlight) {
  // The continuous law has no deviation at all (1.6). The sampled correction computer reads
  // phi at t_k while the aircraft keeps flying north over the step: that leaves an O(dt)
  // residue (2.4e-6 rad at dt = 0.1 s near 80 deg at 600 m/s). It must halve with dt, and
  // at dt = 0.02 s the corrected compass keeps |alpha| <= 1e-6 rad on the whole flight.
  const auto sc = load("aircraft-high-latitude.yaml");
  const RunRows fine = run(with_dt(sc, 0.02));
  double max_lat = 0.0, max_speed = 0.0;
  for (const auto& r : fine.rows) {
    max_lat = std::max(max_lat, r.lat);
    max_speed = std::max(max_speed, std::hypot(r.vn, r.ve));
  }
  EXPECT_GT(max_lat, 79.0 * M_PI / 180);  // the flight really goes that far north
  EXPECT_EQ(max_speed, 600.0);
  const double e02 = max_abs_alpha(fine);
  EXPECT_LE(e02, 1e-6);
  const double e10 = max_abs_alpha(run(sc)), e05 = max_abs_alpha(run(with_dt(sc, 0.05)));
  EXPECT_NEAR(e10 / e05, 2.0, 0.1);
  std::printf("aircraft, corrected: max |alpha| = %.3e (dt 0.1), %.3e (dt 0.05), %.3e rad (dt 0.02)\n", e10, e05,
              e02);
}

TEST(CorrectedLaw, NoSpeedDeviationOnAShipVoyage) {
  const auto sc = load("ship-voyage.yaml");
  double worst = 0.0;
  for (const auto& r : run(sc).rows) worst = std::max(worst, std::fabs(r.alpha));
  EXPECT_LE(worst, 1e-6);
  std::printf("ship, corrected: max |alpha| = %.3e rad\n", worst);
}

TEST(SpeedUncorrectedLaw, ShowsTheClassicalDeviationOnAShipVoyage) {
  auto sc = load("ship-voyage.yaml");
  sc.correction.law = "speed_uncorrected";
  const auto rows = run(sc).rows;
  // The last step of each long leg (7200 s north, 21600 s south), long after the ~110 s
  // transient. Row k carries the leg flown over [t_k, t_k + dt), so leg 1 ends at row 71999.
  for (const std::size_t k : {std::size_t{71999}, std::size_t{216000}}) {
    const Row& r = rows.at(k);
    const double predicted = classical_deviation(sc, r);
    EXPECT_GT(std::fabs(predicted), 0.01);  // about 1.6 deg: the deviation is really there
    EXPECT_NEAR(r.alpha, predicted, 0.01 * std::fabs(predicted)) << "t = " << r.t;
    std::printf("ship, uncorrected, t = %.0f s: alpha = %.6f deg, classical prediction %.6f deg\n", r.t,
                r.alpha * 180 / M_PI, predicted * 180 / M_PI);
  }
}

TEST(SpeedUncorrectedLaw, ShowsTheClassicalDeviationOnAnAircraftLeg) {
  auto sc = load("aircraft-high-latitude.yaml");
  sc.correction.law = "speed_uncorrected";
  const auto rows = run(sc).rows;
  const Row& r = rows.at(17999);  // end of the 1500 s cruise at 600 m/s, course 15 deg
  const double predicted = classical_deviation(sc, r);
  std::printf("aircraft, uncorrected, t = %.0f s: alpha = %.6f deg, classical prediction %.6f deg\n", r.t,
              r.alpha * 180 / M_PI, predicted * 180 / M_PI);
  EXPECT_NEAR(r.alpha, predicted, 0.01 * std::fabs(predicted));
}

// The linear prediction from (1.7) with the biased torques. The biased law differs from the
// exact one by dM(x) = law(x; v + b) - law(x; v): a constant forcing dM(0) plus a change of the
// loop's matrix, J = d(dM)/dx (the law reads v in cos/sin(psi + alpha)). With G the torque
// input of (1.1) linearised at the equilibrium (alpha' += M_x*/H, beta' += M_zeta/H,
// gamma' -= M_y1/Xi, delta' += M_z/Xi), the steady state is x = -(A + G J)^-1 G dM(0).
Eigen::Vector4d biased_steady_state(const config::Scenario& sc, double lat, double speed, double course,
                                    double bias) {
  const auto& g = sc.gyrosphere.params;
  const auto c = laws::roitenberg_constants(g, sc.correction.gains, sc.earth);
  const auto forcing = [&](const Eigen::Vector4d& x) {
    const model::Measurement m{x[1], x[2], course + x[0]};
    const auto b = laws::roitenberg1965(c, m, speed + bias, lat);
    const auto e = laws::roitenberg1965(c, m, speed, lat);
    return Eigen::Vector4d((b.m_xstar - e.m_xstar) / g.H(), (b.m_zeta - e.m_zeta) / g.H(),
                           -(b.m_y1 - e.m_y1) / g.Xi(), (b.m_z - e.m_z) / g.Xi());
  };
  Eigen::Matrix4d j;
  const double h = 1e-6;
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector4d up = Eigen::Vector4d::Zero(), down = Eigen::Vector4d::Zero();
    up[i] = h;
    down[i] = -h;
    j.col(i) = (forcing(up) - forcing(down)) / (2 * h);
  }
  const Eigen::Matrix4d a = model::variational_matrix(g, sc.earth, sc.correction.gains, lat,
                                                      speed * std::cos(course), speed * std::sin(course));
  return -(a + j).inverse() * forcing(Eigen::Vector4d::Zero());
}

TEST(InstrumentErrors, SpeedLogBiasDueEastMatchesTheLinearPrediction) {
  // Due east along a parallel: v_N = 0 keeps phi constant, (1.7) is time-invariant.
  auto sc = load("ship-voyage.yaml");
  sc.vehicle.legs = {{14400.0, 10.0, M_PI / 2}};
  sc.cosim.duration = 14400.0;
  sc.cosim.steps = 144000;
  sc.vehicle.instruments.speed_bias = 0.5;
  const Row end = run(sc).rows.back();
  const Eigen::Vector4d steady = biased_steady_state(sc, end.lat, 10.0, M_PI / 2, 0.5);
  EXPECT_GT(std::fabs(steady[0]), 1e-6);
  EXPECT_NEAR(end.alpha, steady[0], 1e-4 * std::fabs(steady[0]));
  std::printf("speed-log bias 0.5 m/s due east at %.1f deg: alpha = %.6e rad, (1.7) predicts %.6e rad\n",
              end.lat * 180 / M_PI, end.alpha, steady[0]);
}

TEST(InstrumentErrors, SpeedLogBiasDueNorthMatchesTheLinearPrediction) {
  // Due north the bias acts like a speed deviation of b: about b / (R U cos phi) in alpha.
  // phi drifts slowly (1.6e-6 rad/s), so the prediction is quasi-static.
  auto sc = load("ship-voyage.yaml");
  sc.vehicle.legs = {{14400.0, 10.0, 0.0}};
  sc.cosim.duration = 14400.0;
  sc.cosim.steps = 144000;
  sc.vehicle.instruments.speed_bias = 0.5;
  const Row end = run(sc).rows.back();
  const Eigen::Vector4d steady = biased_steady_state(sc, end.lat, 10.0, 0.0, 0.5);
  EXPECT_GT(std::fabs(steady[0]), 1e-3);  // about 0.08 deg: a real heading error
  EXPECT_NEAR(end.alpha, steady[0], 1e-3 * std::fabs(steady[0]));
  std::printf("speed-log bias 0.5 m/s due north at %.1f deg: alpha = %.6e rad, (1.7) predicts %.6e rad\n",
              end.lat * 180 / M_PI, end.alpha, steady[0]);
}
