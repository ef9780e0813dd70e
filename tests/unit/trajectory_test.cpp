// The trajectory generator against the kinematics of MODEL.md: phi' = v_N / R and
// lon' = v_E / (R cos phi), integrated independently here with RK4.
#include <gtest/gtest.h>

#include <cmath>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/trajectory/trajectory.hpp"

using gyrocosim::config::parse_scenario;
using gyrocosim::trajectory::Trajectory;

namespace {
const std::string kScenario = R"(name: t
gyrosphere: {model: two_rotor, B: 0.70710678, epsilon_deg: 45, kappa: 0.0016}
correction: {K: 3.6}
vehicle: {start: {lat_deg: 30, lon_deg: 10},
          legs: [{duration: 300, speed: 250, course_deg: 0}, {duration: 600, speed: 600, course_deg: 135},
                 {duration: 100, speed: 300, course_deg: 90}, {duration: 100, speed: 0, course_deg: 270}]}
cosim: {dt: 0.1, duration: 1100}
)";

struct Kin {
  double lat, lon;
};

// RK4 of the kinematics over one leg.
Kin integrate(Kin s, double vn, double ve, double seconds, double R) {
  const int n = 2000;  // RK4 truncation is far below rounding here; more steps only add rounding
  const double h = seconds / n;
  auto f = [&](const Kin& k) { return Kin{vn / R, ve / (R * std::cos(k.lat))}; };
  for (int i = 0; i < n; ++i) {
    const Kin k1 = f(s);
    const Kin k2 = f({s.lat + 0.5 * h * k1.lat, s.lon + 0.5 * h * k1.lon});
    const Kin k3 = f({s.lat + 0.5 * h * k2.lat, s.lon + 0.5 * h * k2.lon});
    const Kin k4 = f({s.lat + h * k3.lat, s.lon + h * k3.lon});
    s.lat += h / 6 * (k1.lat + 2 * k2.lat + 2 * k3.lat + k4.lat);
    s.lon += h / 6 * (k1.lon + 2 * k2.lon + 2 * k3.lon + k4.lon);
  }
  return s;
}
}  // namespace

TEST(Trajectory, LegsFollowTheKinematics) {
  const auto sc = parse_scenario(kScenario, "t.yaml");
  const Trajectory tr(sc);
  const double R = sc.earth.radius;
  Kin ref{30 * M_PI / 180, 10 * M_PI / 180};
  std::int64_t step = 0;
  for (const auto& leg : sc.vehicle.legs) {
    const auto at = tr.at(step);
    EXPECT_NEAR(at.lat, ref.lat, 1e-12);
    EXPECT_NEAR(at.lon, ref.lon, 1e-12);
    EXPECT_NEAR(at.speed, leg.speed, 0);
    EXPECT_NEAR(at.vn, leg.speed * std::cos(leg.course), 1e-12);
    EXPECT_NEAR(at.ve, leg.speed * std::sin(leg.course), 1e-12);
    ref = integrate(ref, at.vn, at.ve, leg.duration, R);
    step += std::llround(leg.duration / sc.cosim.dt);
  }
  // The last leg stands still; the end of the run lies at the end of the legs.
  const auto end = tr.at(sc.cosim.steps);
  EXPECT_NEAR(end.lat, ref.lat, 1e-12);
  EXPECT_NEAR(end.lon, ref.lon, 1e-12);
}

TEST(Trajectory, RatesMatchMODELKinematicsWithinALeg) {
  const auto sc = parse_scenario(kScenario, "t.yaml");
  const Trajectory tr(sc);
  const double R = sc.earth.radius;
  // Central differences over two steps inside the second leg (course 135 deg).
  const auto a = tr.at(4000), b = tr.at(4001), c = tr.at(4002);
  EXPECT_NEAR((c.lat - a.lat) / 0.2, b.vn / R, 1e-13);
  EXPECT_NEAR((c.lon - a.lon) / 0.2, b.ve / (R * std::cos(b.lat)), 1e-12);
  EXPECT_LT(b.vn, 0.0);  // course 135 deg: south-east
  EXPECT_GT(b.ve, 0.0);
}

TEST(Trajectory, TheLegFlownOverAStepStartsAtThatStep) {
  const auto sc = parse_scenario(kScenario, "t.yaml");
  const Trajectory tr(sc);
  EXPECT_DOUBLE_EQ(tr.at(2999).speed, 250.0);
  EXPECT_DOUBLE_EQ(tr.at(3000).speed, 600.0);  // the second leg starts at t = 300 s
  EXPECT_NEAR(tr.at(3000).course, 135 * M_PI / 180, 1e-15);
  EXPECT_NEAR(tr.at(10500).course, 270 * M_PI / 180, 1e-15);
}

TEST(Trajectory, InstrumentErrors) {
  gyrocosim::model::VehicleState v;
  v.speed = 200;
  v.lat = 0.5;
  gyrocosim::config::InstrumentErrors e;
  e.speed_bias = 2.0;
  e.speed_scale = 0.01;
  e.lat_bias = 1e-3;
  const auto m = gyrocosim::trajectory::instruments(v, e);
  EXPECT_DOUBLE_EQ(m.speed, 1.01 * 200 + 2.0);
  EXPECT_DOUBLE_EQ(m.lat, 0.501);
  const auto exact = gyrocosim::trajectory::instruments(v, {});
  EXPECT_EQ(exact.speed, 200.0);
  EXPECT_EQ(exact.lat, 0.5);
}
