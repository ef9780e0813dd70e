// Correction laws loaded at run time through the C ABI of plugin_abi.h: the example plugin
// gives the same files as the built-in law, bit for bit; broken plugins stop with a clear error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/laws/correction_law.hpp"
#include "gyrocosim/sim/local_run.hpp"

namespace fs = std::filesystem;
using namespace gyrocosim;

namespace {
const std::string kLib = std::string(GYROCOSIM_BINARY_DIR) + "/lib/";

config::Scenario scenario(const std::string& law_line) {
  return config::parse_scenario(
      "name: plugin\n"
      "gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016, initial: {alpha_deg: 1}}\n"
      "correction: {" + law_line + ", K: 3.6, mu: 0.005, sigma: 0.04}\n"
      "vehicle: {start: {lat_deg: 55, lon_deg: 0}, legs: [{duration: 100, speed: 400, course_deg: 30},\n"
      "          {duration: 100, speed: 600, course_deg: 200}]}\n"
      "cosim: {dt: 0.1, duration: 200}\n",
      "plugin.yaml");
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string error_of(const config::Scenario& s) {
  try {
    auto law = laws::make_law(s);
    model::Torques t{};
    for (int k = 0; k < 20; ++k) {
      t = law->torques({0.0, 0.0, 0.5}, {100.0, 0.5}, 0.1 * k);
      laws::check_finite(t, law->name(), 0.1 * k);
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(Plugin, ExamplePluginGivesTheSameFilesAsTheBuiltInLaw) {
  const fs::path base = fs::temp_directory_path() / ("gyrocosim-plugin-" + std::to_string(::getpid()));
  sim::run_local(scenario("law: roitenberg1965"), (base / "builtin").string());
  sim::run_local(scenario("law: plugin, path: " + kLib + "libgyrocosim_example_law.so"), (base / "plugin").string());
  for (const char* f : {"truth.csv", "measurements.csv", "torques.csv", "vehicle.csv"}) {
    const std::string a = read_all(base / "builtin" / f), b = read_all(base / "plugin" / f);
    EXPECT_GT(a.size(), 10000u);
    EXPECT_TRUE(a == b) << f << " differs between the plugin and roitenberg1965";
  }
  fs::remove_all(base);
}

TEST(Plugin, ExamplePluginParametersAreValidated) {
  const std::string msg =
      error_of(scenario("law: plugin, path: " + kLib + "libgyrocosim_example_law.so, params: {speed_weight: 2}"));
  EXPECT_NE(msg.find("speed_weight"), std::string::npos) << msg;
  EXPECT_NE(msg.find("refused its configuration"), std::string::npos) << msg;
  // speed_weight 0 is the speed-uncorrected compass: it must differ from the full law.
  auto weighted = laws::make_law(scenario("law: plugin, path: " + kLib + "libgyrocosim_example_law.so, params: {speed_weight: 0}"));
  auto uncorrected = laws::make_law([] {
    auto s = scenario("law: speed_uncorrected");
    return s;
  }());
  const auto a = weighted->torques({0.01, 0.002, 0.5}, {300.0, 0.9}, 0.0);
  const auto b = uncorrected->torques({0.01, 0.002, 0.5}, {300.0, 0.9}, 0.0);
  EXPECT_EQ(a.m_zeta, b.m_zeta);
  EXPECT_EQ(a.m_xstar, b.m_xstar);
  EXPECT_EQ(a.m_y1, b.m_y1);
}

TEST(Plugin, BrokenPluginsAreRefusedWithAClearError) {
  const struct {
    const char* lib;
    const char* fragment;
  } cases[] = {
      {"does_not_exist.so", "cannot load the plugin"},
      {"libbroken_law_wrong_abi.so", "plugin ABI version 2, but this gyrocosim speaks version 1"},
      {"libbroken_law_no_entry.so", "no symbol gyrocosim_law_plugin_entry"},
      {"libbroken_law_refuse_config.so", "gain 'g' is missing"},
      {"libbroken_law_nan_torque.so", "M_x* = nan is not finite"},
      {"libbroken_law_fail_call.so", "sensor bus timeout"},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(scenario("law: plugin, path: " + kLib + c.lib));
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << c.lib << ": " << msg;
  }
}

TEST(Plugin, NonFiniteTorquesStopTheRunAndKeepTheRowsBefore) {
  const fs::path dir = fs::temp_directory_path() / ("gyrocosim-plugin-nan-" + std::to_string(::getpid()));
  EXPECT_THROW(sim::run_local(scenario("law: plugin, path: " + kLib + "libbroken_law_nan_torque.so"), dir.string()),
               std::runtime_error);
  const std::string truth = read_all(dir / "truth.csv");
  // Steps 0..9 (t < 1 s) are on disk, complete; step 10 has the NaN torque and is not.
  EXPECT_EQ(std::count(truth.begin(), truth.end(), '\n'), 11);  // the header and steps 0..9
  EXPECT_NE(truth.find("\n9,0.9"), std::string::npos);
  EXPECT_EQ(truth.find("\n10,"), std::string::npos);
  EXPECT_EQ(truth.find("nan"), std::string::npos);
  EXPECT_NE(read_all(dir / "summary.json").find("\"status\": \"failed\""), std::string::npos);
  fs::remove_all(dir);
}
