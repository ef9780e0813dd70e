// Manoeuvring legs (turn_rate_deg_s, acceleration) against MODEL.md's kinematics
// phi' = v_N / R, lon' = v_E / (R cos phi), v_N = v cos psi, v_E = v sin psi, integrated
// independently here (RK4 in long double on a fine grid); their validation over the whole
// leg; legs that omit speed or course.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/tracks/leg.hpp"
#include "gyrocosim/trajectory/trajectory.hpp"

using gyrocosim::config::parse_scenario;
using gyrocosim::trajectory::Trajectory;
namespace tracks = gyrocosim::tracks;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kR = 6.371e6;

struct Kin {
  long double lat, lon;
};

// RK4 of the kinematics with v(t) = v0 + a t, psi(t) = psi0 + w t, from (lat0, 0) over [0, T].
Kin integrate(double lat0, double v0, double psi0, double a, double w, double T) {
  const long n = 20000;  // RK4's truncation is below long double's rounding here
  const long double h = static_cast<long double>(T) / n;
  auto f = [&](long double t, const Kin& k) {
    const long double v = v0 + a * t, psi = psi0 + w * t;
    return Kin{v * std::cos(psi) / kR, v * std::sin(psi) / (kR * std::cos(k.lat))};
  };
  Kin s{lat0, 0.0L};
  for (long i = 0; i < n; ++i) {
    const long double t = i * h;
    const Kin k1 = f(t, s);
    const Kin k2 = f(t + h / 2, {s.lat + h / 2 * k1.lat, s.lon + h / 2 * k1.lon});
    const Kin k3 = f(t + h / 2, {s.lat + h / 2 * k2.lat, s.lon + h / 2 * k2.lon});
    const Kin k4 = f(t + h, {s.lat + h * k3.lat, s.lon + h * k3.lon});
    s.lat += h / 6 * (k1.lat + 2 * k2.lat + 2 * k3.lat + k4.lat);
    s.lon += h / 6 * (k1.lon + 2 * k2.lon + 2 * k3.lon + k4.lon);
  }
  return s;
}

struct Case {
  const char* what;
  double lat0_deg, v0, psi0_deg, a, w_deg_s, T;
};

const Case kCases[] = {
    {"ship: 180 deg turn at 3 deg/s", 45, 10, 0, 0, 3, 60},
    {"ship: rapid change of speed", 30, 2, 60, 0.1, 0, 200},
    {"aircraft: accelerating turn to port", 60, 200, 300, 2, -1.5, 240},
    {"full circles at high latitude", 85, 250, 10, 0, 2, 900},
    {"from rest, turning", -40, 0, 170, 0.5, 0.4, 300},
    {"decelerating to rest on a turn", 10, 30, 90, -0.15, 0.7, 200},
    {"straight east, accelerating", 20, 50, 90, 0.3, 0, 400},
    {"slow turn (series branch of f and g)", 50, 600, 45, 0, 0.001, 600},
};

}  // namespace

// The position and velocity of every case, at several times inside the leg, against the
// independent integration: the position within 1e-9 of the distance flown.
TEST(Manoeuvre, ExactMotionAgainstAnIndependentIntegration) {
  for (const Case& c : kCases) {
    const double a = c.a;
    const tracks::LegKinematics leg{c.lat0_deg * kDeg, c.v0, c.psi0_deg * kDeg, a, c.w_deg_s * kDeg};
    const tracks::LegMotion motion(leg, 0.0, c.T, {});
    for (const double frac : {0.013, 0.37, 0.5, 0.81, 1.0}) {
      const double t = frac * c.T;
      const Kin ref = integrate(leg.lat0, c.v0, leg.course0, a, leg.turn_rate, t);
      const auto s = motion.at(t);
      const double distance = c.v0 * t + 0.5 * a * t * t;
      const double north_err = kR * std::fabs(static_cast<double>(s.lat - ref.lat));
      const double east_err = kR * std::cos(s.lat) * std::fabs(static_cast<double>(s.lon - ref.lon));
      EXPECT_LT(north_err, 1e-9 * distance) << c.what << " at t = " << t;
      EXPECT_LT(east_err, 1e-9 * distance) << c.what << " at t = " << t;
      const double v = c.v0 + a * t, psi = leg.course0 + leg.turn_rate * t;
      EXPECT_NEAR(s.speed, v, 1e-12 * (1 + v)) << c.what;
      EXPECT_NEAR(s.vn, v * std::cos(psi), 1e-9) << c.what;
      EXPECT_NEAR(s.ve, v * std::sin(psi), 1e-9) << c.what;
      EXPECT_NEAR(std::remainder(s.course - psi, 2 * M_PI), 0.0, 1e-12) << c.what;
      EXPECT_GE(s.course, 0.0);
      EXPECT_LT(s.course, 2 * M_PI);
    }
  }
}

// A positive turn rate turns clockwise, seen from above: from north towards east.
TEST(Manoeuvre, PositiveTurnRateTurnsToStarboard) {
  const tracks::LegMotion motion({0.5, 10, 0, 0, 3 * kDeg}, 0.0, 30, {});
  const auto s = motion.at(10);
  EXPECT_NEAR(s.course, 30 * kDeg, 1e-12);
  EXPECT_GT(s.ve, 0.0);
  EXPECT_GT(s.lon, 0.0);
}

// The extreme latitude of a turning leg lies inside it, where the course crosses east or west.
TEST(Manoeuvre, MaxLatitudeIsFoundInsideTheLeg) {
  // North at 1000 m/s while turning 180 deg in 180 s: back at the start's latitude at the end,
  // 1000 / w = 57.3 km (0.515 deg) further north half-way.
  const tracks::LegKinematics leg{89.0 * kDeg, 1000, 0, 0, 1 * kDeg};
  EXPECT_NEAR(tracks::leg_latitude(leg, kR, 180), leg.lat0, 1e-15);
  EXPECT_NEAR(tracks::leg_max_abs_latitude(leg, kR, 180), leg.lat0 + 1000 / (1 * kDeg) / kR, 1e-15);
}

namespace {
std::string scenario(const std::string& legs, double lat = 45, double duration = 300) {
  return "name: m\n"
         "gyrosphere: {model: two_rotor, B: 0.70710678, epsilon_deg: 45, kappa: 0.0016}\n"
         "correction: {K: 3.6}\n"
         "vehicle: {start: {lat_deg: " + std::to_string(lat) + "}, legs: [" + legs + "]}\n"
         "cosim: {dt: 0.1, duration: " + std::to_string(duration) + "}\n";
}

void expect_error(const std::string& text, const std::vector<std::string>& parts) {
  try {
    parse_scenario(text, "m.yaml");
    FAIL() << "accepted:\n" << text;
  } catch (const gyrocosim::config::ConfigError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << "\nlacks: " << p;
  }
}
}  // namespace

TEST(Manoeuvre, OmittedSpeedAndCourseContinueFromThePreviousLegsEnd) {
  const auto sc = parse_scenario(scenario("{duration: 100, speed: 10, course_deg: 350, turn_rate_deg_s: 0.5, acceleration: 0.05},"
                                          " {duration: 100}, {duration: 100, speed: 3}"),
                                 "m.yaml");
  ASSERT_EQ(sc.vehicle.legs.size(), 3u);
  EXPECT_DOUBLE_EQ(sc.vehicle.legs[1].speed, 15.0);
  EXPECT_NEAR(sc.vehicle.legs[1].course, 40 * kDeg, 1e-14);  // 350 + 50 deg, normalised
  EXPECT_EQ(sc.vehicle.legs[1].turn_rate, 0.0);             // rates are not inherited
  EXPECT_NEAR(sc.vehicle.legs[2].course, 40 * kDeg, 1e-14);
  EXPECT_EQ(sc.vehicle.legs[2].speed, 3.0);
  // The trajectory is continuous across the boundary: the second leg starts where the first ended.
  const Trajectory tr(sc);
  const tracks::LegMotion first({45 * kDeg, 10, 350 * kDeg, 0.05, 0.5 * kDeg}, 0.0, 100, {});
  const auto end1 = first.at(100), start2 = tr.at(1000), next = tr.at(1001);
  EXPECT_EQ(start2.lat, end1.lat);
  EXPECT_EQ(start2.lon, end1.lon);
  EXPECT_EQ(start2.speed, 15.0);
  EXPECT_NEAR(next.lat - start2.lat, 15.0 * std::cos(40 * kDeg) * 0.1 / kR, 1e-15);
}

TEST(Manoeuvre, ValidationOverTheWholeLeg) {
  // Speed: 10 m/s - 0.05 x 300 s = -5 m/s at the end.
  expect_error(scenario("{duration: 300, speed: 10, course_deg: 0, acceleration: -0.05}"),
               {"m.yaml:4", "vehicle.legs[0].acceleration", "-0.05", "-5 m/s", "speed >= 0 over the whole leg"});
  // Reaching exactly 0 at the end is allowed.
  EXPECT_NO_THROW(parse_scenario(scenario("{duration: 200, speed: 10, course_deg: 0, acceleration: -0.05}, {duration: 100}"),
                                 "m.yaml"));
  // An omitted speed inherits 0: a further deceleration is refused.
  expect_error(scenario("{duration: 200, speed: 10, course_deg: 0, acceleration: -0.05}, {duration: 100, acceleration: -0.01}"),
               {"vehicle.legs[1].acceleration", "speed >= 0"});
  // The pole is crossed half-way through a leg that ends where it started (see above).
  expect_error(scenario("{duration: 180, speed: 1000, course_deg: 0, turn_rate_deg_s: 1}", 89.5, 180),
               {"vehicle.legs", "legs[0]", "90.01", "|lat| < 90 deg"});
  EXPECT_NO_THROW(parse_scenario(scenario("{duration: 180, speed: 1000, course_deg: 0, turn_rate_deg_s: 1}", 89.4, 180),
                                 "m.yaml"));
  expect_error(scenario("{duration: 300, speed: 10, course_deg: 0, turn_rate_deg_s: 91}"),
               {"vehicle.legs[0].turn_rate_deg_s", "91", "[-90, 90]"});
  expect_error(scenario("{duration: 300, speed: 10, course_deg: 0, acceleration: 101}"),
               {"vehicle.legs[0].acceleration", "101", "[-100, 100]"});
  expect_error(scenario("{duration: 300, course_deg: 0}"), {"vehicle.legs[0].speed", "missing required key"});
  expect_error(scenario("{duration: 300, speed: 1}"), {"vehicle.legs[0].course_deg", "missing required key"});
  expect_error(scenario("{duration: 300, speed: 1, course_deg: 0, turn_rate: 1}"), {"vehicle.legs[0].turn_rate", "unknown key"});
}

// Through the scenario and the trajectory: every step of a turning, accelerating run against
// the independent integration, across a leg boundary into a constant leg.
TEST(Manoeuvre, TrajectoryStepsFollowTheKinematics) {
  const auto sc = parse_scenario(scenario("{duration: 60, speed: 10, course_deg: 0, turn_rate_deg_s: 3, acceleration: 0.1},"
                                          " {duration: 240}"),
                                 "m.yaml");
  const Trajectory tr(sc);
  const Kin at60 = integrate(45 * kDeg, 10, 0, 0.1, 3 * kDeg, 60);
  const auto s = tr.at(600);
  EXPECT_NEAR(s.lat, static_cast<double>(at60.lat), 1e-9 * 960 / kR);
  EXPECT_NEAR(s.lon, static_cast<double>(at60.lon), 1e-9 * 960 / (kR * std::cos(s.lat)));
  EXPECT_NEAR(s.speed, 16.0, 1e-12);
  EXPECT_NEAR(s.course, M_PI, 1e-12);
  // The constant leg flies on from there: due south at 16 m/s.
  const auto end = tr.at(3000);
  EXPECT_NEAR(end.lat, s.lat - 16.0 * 240 / kR, 1e-13);
  EXPECT_NEAR(end.lon, s.lon, 1e-13);
}
