// The correction laws: (1.2)-(1.3) at hand-checked points, the built-in variants and the
// registry's errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/laws/correction_law.hpp"
#include "gyrocosim/laws/roitenberg1965.hpp"

namespace {

using namespace gyrocosim;
using model::Measurement;
using model::Torques;

constexpr double kPi = 3.14159265358979323846;

config::Scenario two_rotor_scenario(const std::string& law) {
  config::Scenario s;
  s.source = "scenario.yaml";
  s.gyrosphere.model = model::GyroModel::two_rotor;
  s.gyrosphere.params.B = 0.9;
  s.gyrosphere.params.epsilon = 0.6;
  s.correction.law = law;
  s.correction.gains = model::LawGains{2.5, 0.02, 0.07};
  return s;
}

config::Scenario single_rotor_scenario() {
  config::Scenario s = two_rotor_scenario("single_rotor");
  s.gyrosphere.model = model::GyroModel::single_rotor;
  s.gyrosphere.params.epsilon = 0.0;
  s.gyrosphere.params.kappa = 0.0;
  return s;
}

std::string config_error_of(const config::Scenario& s) {
  try {
    laws::make_law(s);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "make_law did not throw ConfigError for law " << s.correction.law;
  return {};
}

laws::RoitenbergConstants constants_of(const config::Scenario& s) {
  return laws::roitenberg_constants(s.gyrosphere.params, s.correction.gains, s.earth);
}

TEST(Roitenberg1965, ConstantsAreTheRestValues) {
  const config::Scenario s = two_rotor_scenario("roitenberg1965");
  const laws::RoitenbergConstants c = constants_of(s);
  EXPECT_DOUBLE_EQ(c.H, 2 * 0.9 * std::cos(0.6));
  EXPECT_DOUBLE_EQ(c.Xi, 2 * 0.9 * std::sin(0.6));
  EXPECT_EQ(c.gains.K, 2.5);
  EXPECT_EQ(c.earth.radius, s.earth.radius);
}

// Points where (1.2)-(1.3) reduce to one or two terms each, worked out by hand.
TEST(Roitenberg1965, HandCheckedPoints) {
  const config::Scenario s = two_rotor_scenario("roitenberg1965");
  const laws::RoitenbergConstants c = constants_of(s);
  const double H = c.H, Xi = c.Xi, K = 2.5, mu = 0.02, sigma = 0.07;
  const double U = s.earth.rotation_rate, R = s.earth.radius;
  const double phi = 0.7;

  // Level, no gamma, at rest: M_zeta = 0, M_z = 0, M_x* = H U sin phi, M_y1 = -Xi U cos phi.
  Torques t = laws::roitenberg1965(c, Measurement{0, 0, 0.4}, 0.0, phi);
  EXPECT_DOUBLE_EQ(t.m_zeta, 0.0);
  EXPECT_DOUBLE_EQ(t.m_z, 0.0);
  EXPECT_DOUBLE_EQ(t.m_xstar, H * U * std::sin(phi));
  EXPECT_DOUBLE_EQ(t.m_y1, -Xi * U * std::cos(phi));

  // Level, moving along the z axis (psi + alpha = 0): M_zeta = -H v/R; the sin terms vanish.
  const double v = 250.0;
  t = laws::roitenberg1965(c, Measurement{0, 0, 0.0}, v, phi);
  EXPECT_DOUBLE_EQ(t.m_zeta, -H * v / R);
  EXPECT_DOUBLE_EQ(t.m_xstar, H * U * std::sin(phi));
  EXPECT_DOUBLE_EQ(t.m_y1, -Xi * U * std::cos(phi));

  // Level, moving across it (psi + alpha = 90 deg).
  t = laws::roitenberg1965(c, Measurement{0, 0, kPi / 2}, v, phi);
  EXPECT_NEAR(t.m_zeta, 0.0, 1e-20);
  EXPECT_DOUBLE_EQ(t.m_xstar, H * (U * std::sin(phi) + v / R * std::tan(phi)));
  EXPECT_DOUBLE_EQ(t.m_y1, -Xi * (U * std::cos(phi) + v / R));

  // Tilted by 90 deg in beta (only the sin beta terms) with gamma = 30 deg, at rest.
  t = laws::roitenberg1965(c, Measurement{kPi / 2, kPi / 6, 0.0}, 0.0, phi);
  EXPECT_NEAR(t.m_zeta, -mu * K, 1e-15);
  EXPECT_NEAR(t.m_z, -K * 0.5, 1e-15);
  EXPECT_NEAR(t.m_xstar, K, 1e-15);
  EXPECT_NEAR(t.m_y1, -Xi * U * std::sin(phi) + sigma * K * 0.5, 1e-15);

  // Tilted by 90 deg, moving across: M_x* gains -H v/R, M_y1 the tan phi term.
  t = laws::roitenberg1965(c, Measurement{kPi / 2, 0.0, kPi / 2}, v, phi);
  EXPECT_NEAR(t.m_xstar, -H * v / R + K, 1e-15);
  EXPECT_NEAR(t.m_y1, -Xi * (U * std::sin(phi) + v / R * std::tan(phi)), 1e-15);
}

TEST(Registry, BuiltInLawsAreListedInOrder) {
  const std::vector<std::string> names = laws::registered_laws();
  ASSERT_GE(names.size(), 3u);
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  for (const char* want : {"roitenberg1965", "single_rotor", "speed_uncorrected"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
  }
}

TEST(Registry, UnknownLawIsAConfigErrorListingTheKnownOnes) {
  const std::string msg = config_error_of(two_rotor_scenario("roitenberg1966"));
  EXPECT_NE(msg.find("scenario.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("correction.law"), std::string::npos) << msg;
  EXPECT_NE(msg.find("roitenberg1966"), std::string::npos) << msg;
  for (const char* known : {"roitenberg1965", "single_rotor", "speed_uncorrected"}) {
    EXPECT_NE(msg.find(known), std::string::npos) << msg;
  }
}

TEST(Registry, PluginWithoutALibraryIsRefused) {
  const std::string msg = config_error_of(two_rotor_scenario("plugin"));
  EXPECT_NE(msg.find("correction.path"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
}

TEST(Registry, LawThatDoesNotFitThePlantModelIsRefused) {
  for (const char* two_rotor_law : {"roitenberg1965", "speed_uncorrected"}) {
    config::Scenario s = single_rotor_scenario();
    s.correction.law = two_rotor_law;
    const std::string msg = config_error_of(s);
    EXPECT_NE(msg.find("two_rotor"), std::string::npos) << msg;
    EXPECT_NE(msg.find("single_rotor"), std::string::npos) << msg;
    EXPECT_NE(msg.find("gyrosphere.model"), std::string::npos) << msg;
  }
  const std::string msg = config_error_of(two_rotor_scenario("single_rotor"));
  EXPECT_NE(msg.find("requires gyrosphere.model single_rotor"), std::string::npos) << msg;
}

TEST(Registry, GainsOutOfRangeAreRefusedByKey) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const char* law : {"roitenberg1965", "speed_uncorrected", "single_rotor"}) {
    const config::Scenario base = std::string(law) == "single_rotor" ? single_rotor_scenario() : two_rotor_scenario(law);
    for (double k : {0.0, -3.6, nan}) {
      config::Scenario s = base;
      s.correction.gains.K = k;
      const std::string msg = config_error_of(s);
      EXPECT_NE(msg.find("correction.K"), std::string::npos) << msg;
      EXPECT_NE(msg.find("> 0"), std::string::npos) << msg;
    }
    config::Scenario s = base;
    s.correction.gains.mu = -0.1;
    EXPECT_NE(config_error_of(s).find("correction.mu"), std::string::npos);
    s = base;
    s.correction.gains.sigma = -0.1;
    EXPECT_NE(config_error_of(s).find("correction.sigma"), std::string::npos);
    s = base;
    s.correction.gains.mu = 0.0;
    s.correction.gains.sigma = 0.0;
    EXPECT_NO_THROW(laws::make_law(s)) << law;
  }
}

TEST(Laws, RoitenbergLawUsesTheInstrumentsSpeedAndLatitude) {
  const config::Scenario s = two_rotor_scenario("roitenberg1965");
  const auto law = laws::make_law(s);
  EXPECT_EQ(law->name(), "roitenberg1965");
  const Measurement m{0.01, -0.02, 0.8};
  const Torques got = law->torques(m, model::Instruments{420.0, -0.6}, 3.0);
  const Torques want = laws::roitenberg1965(constants_of(s), m, 420.0, -0.6);
  EXPECT_EQ(got.m_zeta, want.m_zeta);
  EXPECT_EQ(got.m_xstar, want.m_xstar);
  EXPECT_EQ(got.m_z, want.m_z);
  EXPECT_EQ(got.m_y1, want.m_y1);
  EXPECT_NE(got.m_zeta, laws::roitenberg1965(constants_of(s), m, 0.0, -0.6).m_zeta);  // the speed matters
}

TEST(Laws, SpeedUncorrectedIsRoitenbergWithZeroSpeed) {
  const config::Scenario s = two_rotor_scenario("speed_uncorrected");
  const auto law = laws::make_law(s);
  EXPECT_EQ(law->name(), "speed_uncorrected");
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Measurement m{u(rng), 3 * u(rng), 3 * u(rng)};
    const model::Instruments inst{600 * std::fabs(u(rng)), 1.4 * u(rng)};
    const Torques got = law->torques(m, inst, 0.1 * i);
    const Torques want = laws::roitenberg1965(constants_of(s), m, 0.0, inst.lat);
    EXPECT_EQ(got.m_zeta, want.m_zeta);
    EXPECT_EQ(got.m_xstar, want.m_xstar);
    EXPECT_EQ(got.m_z, want.m_z);
    EXPECT_EQ(got.m_y1, want.m_y1);
  }
}

TEST(Laws, SingleRotorAppliesOnlyMZetaAndMXStarWithHEqualTwoB) {
  const config::Scenario s = single_rotor_scenario();
  const auto law = laws::make_law(s);
  EXPECT_EQ(law->name(), "single_rotor");
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    // gamma != 0 although a single rotor has none: M_z, M_y1 must stay 0 whatever is measured.
    const Measurement m{u(rng), 3 * u(rng), 3 * u(rng)};
    const model::Instruments inst{600 * std::fabs(u(rng)), 1.4 * u(rng)};
    const Torques got = law->torques(m, inst, 0.0);
    EXPECT_EQ(got.m_z, 0.0);
    EXPECT_EQ(got.m_y1, 0.0);
    // (1.2) with eps = 0: H = 2B.
    const double H = 2 * s.gyrosphere.params.B, K = s.correction.gains.K, mu = s.correction.gains.mu;
    const double vr = inst.speed / s.earth.radius, U = s.earth.rotation_rate;
    EXPECT_NEAR(got.m_zeta, -H * vr * std::cos(m.psi_plus_alpha) * std::cos(m.beta) - mu * K * std::sin(m.beta), 1e-15);
    EXPECT_NEAR(got.m_xstar,
                -H * vr * std::sin(m.psi_plus_alpha) * std::sin(m.beta) +
                    H * (U * std::sin(inst.lat) + vr * std::sin(m.psi_plus_alpha) * std::tan(inst.lat)) * std::cos(m.beta) +
                    K * std::sin(m.beta),
                1e-14);
  }
}

TEST(Registry, UserLawsCanBeRegisteredOnceByName) {
  struct Constant final : laws::CorrectionLaw {
    std::string law_name = "test_constant";
    const std::string& name() const override { return law_name; }
    Torques torques(const Measurement&, const model::Instruments&, double) override { return Torques{1, 2, 3, 4}; }
  };
  laws::register_law("test_constant", [](const config::Scenario&) { return std::make_unique<Constant>(); });
  const auto law = laws::make_law(two_rotor_scenario("test_constant"));
  EXPECT_EQ(law->torques({}, {}, 0).m_z, 3.0);
  EXPECT_THROW(laws::register_law("test_constant", [](const config::Scenario&) { return std::make_unique<Constant>(); }),
               std::invalid_argument);
  EXPECT_THROW(laws::register_law("roitenberg1965", [](const config::Scenario&) { return std::make_unique<Constant>(); }),
               std::invalid_argument);
  EXPECT_THROW(laws::register_law("plugin", [](const config::Scenario&) { return std::make_unique<Constant>(); }),
               std::invalid_argument);
  EXPECT_THROW(laws::register_law("empty", laws::LawFactory{}), std::invalid_argument);
}

TEST(CheckFinite, NamesLawTimeTorqueAndValue) {
  EXPECT_NO_THROW(laws::check_finite(Torques{1, -2, 3, -4}, "roitenberg1965", 1.5));
  const double bads[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity()};
  const char* names[] = {"M_zeta", "M_x*", "M_z", "M_y1"};
  for (double bad : bads) {
    for (int i = 0; i < 4; ++i) {
      Torques t{0.1, 0.2, 0.3, 0.4};
      double* slots[] = {&t.m_zeta, &t.m_xstar, &t.m_z, &t.m_y1};
      *slots[i] = bad;
      try {
        laws::check_finite(t, "my_law", 12.5);
        ADD_FAILURE() << "no throw for " << names[i];
      } catch (const std::runtime_error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("my_law"), std::string::npos) << msg;
        EXPECT_NE(msg.find("12.5"), std::string::npos) << msg;
        EXPECT_NE(msg.find(std::string(names[i]) + " = "), std::string::npos) << msg;
        EXPECT_NE(msg.find(std::isnan(bad) ? "nan" : "inf"), std::string::npos) << msg;
      }
    }
  }
}

// A broken latitude instrument makes the law non-finite; check_finite must catch it.
TEST(CheckFinite, CatchesANonFiniteLawOutput) {
  const config::Scenario s = two_rotor_scenario("roitenberg1965");
  const auto law = laws::make_law(s);
  const Torques t = law->torques(Measurement{0, 0, kPi / 2}, model::Instruments{300, std::nan("")}, 0.0);
  EXPECT_THROW(laws::check_finite(t, law->name(), 0.0), std::runtime_error);
}

}  // namespace
