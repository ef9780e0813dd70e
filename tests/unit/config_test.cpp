// The scenario parser: valid files resolve to SI/radians; every kind of bad input is an
// error that names the file, the key, the value and what is allowed.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/config/scenario.hpp"

using gyrocosim::config::ConfigError;
using gyrocosim::config::parse_scenario;

namespace {

const std::string kValid = R"(name: paper-example
earth:      {rotation_rate: 7.292115e-5, radius: 6.371e6}
gyrosphere: {model: two_rotor, B: 0.70710678, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 1.0, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
stability:  {s: 4.0e-5, phi_max_deg: 85, vn_max: 600, ve_max: 600}
vehicle:    {start: {lat_deg: 30, lon_deg: 0},
             legs: [{duration: 300, speed: 250, course_deg: 0}, {duration: 600, speed: 600, course_deg: 135}]}
cosim:      {dt: 0.1, duration: 900, pace: fast}
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Parses and expects an error whose message contains every fragment.
void expect_error(const std::string& text, std::initializer_list<const char*> fragments) {
  try {
    parse_scenario(text, "bad.yaml");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
    for (const char* f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

}  // namespace

TEST(Scenario, ValidFileResolvesToRadiansAndSteps) {
  const auto s = parse_scenario(kValid, "ok.yaml");
  EXPECT_EQ(s.name, "paper-example");
  EXPECT_DOUBLE_EQ(s.gyrosphere.params.epsilon, M_PI / 4);
  EXPECT_DOUBLE_EQ(s.gyrosphere.initial.alpha, M_PI / 180);
  EXPECT_DOUBLE_EQ(s.vehicle.legs[1].course, 135 * M_PI / 180);
  EXPECT_DOUBLE_EQ(s.vehicle.start_lat, M_PI / 6);
  EXPECT_EQ(s.cosim.dt_ns, 100000000);
  EXPECT_EQ(s.cosim.steps, 9000);
  EXPECT_EQ(s.cosim.pace.kind, gyrocosim::config::PaceKind::fast);
  EXPECT_DOUBLE_EQ(s.correction.gains.K, 3.6);
  EXPECT_DOUBLE_EQ(s.stability.phi_max, 85 * M_PI / 180);
  EXPECT_EQ(s.present, gyrocosim::config::kAllSections);
}

TEST(Scenario, EarthDefaultsWhenSectionAbsent) {
  const auto s = parse_scenario(replace(kValid, "earth:      {rotation_rate: 7.292115e-5, radius: 6.371e6}\n", ""), "ok.yaml");
  EXPECT_DOUBLE_EQ(s.earth.rotation_rate, 7.292115e-5);
  EXPECT_DOUBLE_EQ(s.earth.radius, 6.371e6);
}

TEST(Scenario, PaceVariants) {
  auto s = parse_scenario(replace(kValid, "pace: fast", "pace: realtime"), "ok.yaml");
  EXPECT_EQ(s.cosim.pace.kind, gyrocosim::config::PaceKind::realtime);
  s = parse_scenario(replace(kValid, "pace: fast", "pace: 20"), "ok.yaml");
  EXPECT_EQ(s.cosim.pace.kind, gyrocosim::config::PaceKind::factor);
  EXPECT_DOUBLE_EQ(s.cosim.pace.factor, 20.0);
}

TEST(Scenario, OnlyRequiredSectionsNeeded) {
  const std::string box_only = "name: x\ngyrosphere: {model: two_rotor, B: 1, epsilon_deg: 45, kappa: 0.0016}\n"
                               "correction: {K: 3.6}\nstability: {s: 4e-5, phi_max_deg: 85, vn_max: 600, ve_max: 600}\n";
  using namespace gyrocosim::config;
  EXPECT_NO_THROW(parse_scenario(box_only, "a.yaml", kGyrosphere | kCorrection | kStability));
  expect_error(box_only, {"vehicle", "missing required section"});
}

TEST(Scenario, SyntaxError) { expect_error("name: [unclosed\n", {"YAML syntax error"}); }

TEST(Scenario, UnknownKeys) {
  expect_error(replace(kValid, "mu: 0.005", "mu: 0.005, nu: 1"), {"correction.nu", "unknown key"});
  expect_error(kValid + "extra: 1\n", {"extra", "unknown key"});
  expect_error(replace(kValid, "course_deg: 0}", "course_deg: 0, heading: 3}"), {"vehicle.legs[0].heading", "unknown key"});
}

TEST(Scenario, WrongTypes) {
  expect_error(replace(kValid, "K: 3.6", "K: fast"), {"correction.K", "must be a number", "fast"});
  expect_error(replace(kValid, "B: 0.70710678", "B: [1, 2]"), {"gyrosphere.B", "must be a number"});
  expect_error(replace(kValid, "K: 3.6", "K: .nan"), {"correction.K", "finite"});
}

TEST(Scenario, MissingRequiredKeys) {
  expect_error(replace(kValid, "B: 0.70710678, ", ""), {"gyrosphere.B", "missing required key", "> 0"});
  expect_error(replace(kValid, "name: paper-example\n", ""), {"name", "missing required key"});
}

TEST(Scenario, OutOfRangeValues) {
  expect_error(replace(kValid, "lat_deg: 30", "lat_deg: 90"), {"vehicle.start.lat_deg", "90", "(-90, 90)"});
  expect_error(replace(kValid, "dt: 0.1", "dt: 0"), {"cosim.dt", "out of range", "> 0"});
  expect_error(replace(kValid, "dt: 0.1", "dt: -0.1"), {"cosim.dt", "> 0"});
  expect_error(replace(kValid, "duration: 900", "duration: 0"), {"cosim.duration", "> 0"});
  expect_error(replace(kValid, "duration: 900", "duration: 900.05"), {"cosim.duration", "whole number of steps"});
  expect_error(replace(kValid, "speed: 250", "speed: -1"), {"vehicle.legs[0].speed", ">= 0"});
  expect_error(replace(kValid, "epsilon_deg: 45", "epsilon_deg: 90"), {"gyrosphere.epsilon_deg", "(0, 90)"});
  expect_error(replace(kValid, "epsilon_deg: 45", "epsilon_deg: 0"), {"gyrosphere.epsilon_deg", "(0, 90)"});
  expect_error(replace(kValid, "B: 0.70710678", "B: 0"), {"gyrosphere.B", "> 0"});
  expect_error(replace(kValid, "K: 3.6", "K: -3.6"), {"correction.K", "> 0"});
  expect_error(replace(kValid, "pace: fast", "pace: slow"), {"cosim.pace", "slow", "fast, realtime, or a positive"});
  expect_error(replace(kValid, "pace: fast", "pace: -2"), {"cosim.pace", "-2"});
  expect_error(replace(kValid, "beta_deg: 0", "beta_deg: 90"), {"gyrosphere.initial.beta_deg", "(-90, 90)"});
  expect_error(replace(kValid, "delta_deg: 0", "delta_deg: 45"), {"gyrosphere.initial.delta_deg", "(-45, 45)"});
  const std::string with_solver = replace(kValid, "delta_deg: 0}}", "delta_deg: 0}, solver: {initial_step: -1e-7}}");
  expect_error(with_solver, {"gyrosphere.solver.initial_step", "-1e-7", "[0, 1]"});
}

TEST(Scenario, SolverInitialStepDefaultsAndCanBeSet) {
  EXPECT_DOUBLE_EQ(parse_scenario(kValid, "ok.yaml").gyrosphere.solver.initial_step, 1e-7);
  const auto s = parse_scenario(replace(kValid, "delta_deg: 0}}", "delta_deg: 0}, solver: {initial_step: 0}}"), "ok.yaml");
  EXPECT_EQ(s.gyrosphere.solver.initial_step, 0.0);
}

TEST(Scenario, LegsMustBeWholeStepsCoverTheRunAndStayOffThePole) {
  expect_error(replace(kValid, "duration: 300,", "duration: 300.05,"), {"vehicle.legs", "legs[0].duration", "whole number of steps"});
  expect_error(replace(kValid, "duration: 600,", "duration: 500,"), {"vehicle.legs", "cover 800 s", "900 s"});
  // 250 m/s north for 300 s from 30 deg is fine; from 89.5 deg it crosses the pole.
  expect_error(replace(kValid, "lat_deg: 30", "lat_deg: 89.5"), {"vehicle.legs", "legs[0]", "|lat| < 90 deg"});
}

TEST(Scenario, SingleRotorRejectsNonZeroEpsilon) {
  const std::string single = replace(kValid, "model: two_rotor", "model: single_rotor");
  expect_error(single, {"gyrosphere.epsilon_deg", "[0, 0]"});
  const auto s = parse_scenario(replace(single, "epsilon_deg: 45, ", ""), "ok.yaml");
  EXPECT_EQ(s.gyrosphere.model, gyrocosim::config::GyroModel::single_rotor);
  EXPECT_EQ(s.gyrosphere.params.epsilon, 0.0);
}

TEST(Scenario, ResolvedJsonEchoesTheConfiguration) {
  const auto s = parse_scenario(kValid, "ok.yaml");
  const std::string json = gyrocosim::config::resolved_json(s);
  EXPECT_NE(json.find("\"law\": \"roitenberg1965\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"steps\": 9000"), std::string::npos) << json;
  EXPECT_NE(json.find("\"epsilon\": 0.78539816339744828"), std::string::npos) << json;
}

TEST(Scenario, OutputFormats) {
  const auto both = parse_scenario(kValid, "ok.yaml");
  EXPECT_TRUE(both.output.csv && both.output.hdf5);  // the default
  const auto csv = parse_scenario(kValid + "output: {formats: [csv]}\n", "ok.yaml");
  EXPECT_TRUE(csv.output.csv && !csv.output.hdf5);
  const auto h5 = parse_scenario(kValid + "output: {formats: [hdf5]}\n", "ok.yaml");
  EXPECT_TRUE(!h5.output.csv && h5.output.hdf5);
  const auto listed = parse_scenario(kValid + "output:\n  formats: [hdf5, csv]\n", "ok.yaml");
  EXPECT_TRUE(listed.output.csv && listed.output.hdf5);
  // The line of the bad value (line 10: the first after kValid's nine), the key, the value, what is allowed.
  expect_error(kValid + "output: {formats: [csv, parquet]}\n",
               {"bad.yaml:10:", "output.formats[1]", "'parquet'", "csv, hdf5"});
  expect_error(kValid + "output: {formats: [csv, csv]}\n", {"bad.yaml:10:", "output.formats[1]", "given twice"});
  expect_error(kValid + "output: {formats: []}\n", {"output.formats", "non-empty list of csv, hdf5"});
  expect_error(kValid + "output: {formats: csv}\n", {"output.formats", "value csv", "non-empty list"});
  expect_error(kValid + "output: {formats: [[csv]]}\n", {"output.formats[0]", "a list"});
  expect_error(kValid + "output: {}\n", {"output.formats", "missing"});
  expect_error(kValid + "output: {formats: [csv], gzip: 9}\n", {"output.gzip", "unknown key"});
  expect_error(kValid + "output: csv\n", {"output", "must be a mapping"});
}
