// The JSON and the verdict line of gyro-stability.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "gyrocosim/stability/report.hpp"

namespace gs = gyrocosim::stability;
namespace gm = gyrocosim::model;

namespace {

constexpr double kDeg = 0.017453292519943295;

// Top-level keys of a JSON object, with the text of each value (a small scanner: strings,
// nesting; enough for the report's own output).
std::map<std::string, std::string> top_level(const std::string& json) {
  std::map<std::string, std::string> out;
  EXPECT_FALSE(json.empty());
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.back(), '}');
  int depth = 0;
  std::string key;
  std::size_t value_start = 0;
  bool in_string = false;
  std::size_t string_start = 0;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
        if (depth == 1 && key.empty()) key = json.substr(string_start + 1, i - string_start - 1);
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
      string_start = i;
    } else if (c == '{' || c == '[') {
      ++depth;
    } else if (c == '}' || c == ']') {
      if (depth == 1 && !key.empty()) out[key] = json.substr(value_start, i - value_start);
      --depth;
    } else if (c == ':' && depth == 1) {
      value_start = i + 1;
    } else if (c == ',' && depth == 1) {
      out[key] = json.substr(value_start, i - value_start);
      key.clear();
    }
  }
  EXPECT_EQ(depth, 0);
  for (auto& kv : out) {
    const auto b = kv.second.find_first_not_of(' ');
    kv.second = kv.second.substr(b);
  }
  return out;
}

gs::Section2 paper_model(gm::GyroModel kind = gm::GyroModel::two_rotor) {
  gm::GyroParams gyro;
  gyro.B = kind == gm::GyroModel::two_rotor ? 0.70710678118654752 : 0.5;
  gyro.epsilon = kind == gm::GyroModel::two_rotor ? 45.0 * kDeg : 0.0;
  gyro.kappa = 0.0016;
  return gs::Section2(gyro, gm::LawGains{3.6, 0.005, 0.04}, gm::EarthParams{}, 4.0e-5, kind);
}

const std::set<std::string> kKeys = {"holds",         "min_a11",  "min_delta", "a33_star",   "min_delta_star",
                                     "max_phi_m_deg", "max_vn_m", "max_ve_m",  "p_min",      "s_interval",
                                     "max_real_eig"};

std::set<std::string> keys_of(const std::map<std::string, std::string>& m) {
  std::set<std::string> k;
  for (const auto& kv : m) k.insert(kv.first);
  return k;
}

}  // namespace

TEST(StabilityReport, JsonHasExactlyTheKeys) {
  const gs::Section2 m = paper_model();
  const gs::BoxReport r = gs::analyse_box(m, gs::Box{85.0 * kDeg, 600.0, 600.0});
  const std::string json = gs::report_json(m, r);
  EXPECT_EQ(json.find('\n'), std::string::npos) << "one line";
  const auto top = top_level(json);
  EXPECT_EQ(keys_of(top), kKeys);
  EXPECT_EQ(top.at("holds"), "true");
  EXPECT_EQ(top.at("min_a11").rfind("{\"value\": 0.0079", 0), 0u) << top.at("min_a11");
  EXPECT_NE(top.at("min_a11").find("\"at\": {\"phi_deg\": -85, \"vn\": -600, \"ve\": -600}"), std::string::npos);
  EXPECT_EQ(top.at("s_interval").front(), '[');
  EXPECT_NE(top.at("p_min"), "null");
}

TEST(StabilityReport, SingleRotorHasNullTwoRotorEntries) {
  const gs::Section2 m = paper_model(gm::GyroModel::single_rotor);
  const gs::BoxReport r = gs::analyse_box(m, gs::Box{85.0 * kDeg, 600.0, 600.0});
  const auto top = top_level(gs::report_json(m, r));
  EXPECT_EQ(keys_of(top), kKeys);
  EXPECT_EQ(top.at("a33_star"), "null");
  EXPECT_EQ(top.at("min_delta_star"), "null");
  EXPECT_EQ(top.at("p_min"), "null");
  EXPECT_NE(top.at("min_delta"), "null");
  EXPECT_EQ(gs::verdict_line(r),
            "Section 4 verdict: conditions (3.3) HOLD on |phi| <= 85 deg, |v_N| <= 600 m/s, |v_E| <= 600 m/s");
}

TEST(StabilityReport, VerdictLine) {
  const gs::Section2 m = paper_model();
  const gs::BoxReport ok = gs::analyse_box(m, gs::Box{85.0 * kDeg, 600.0, 600.0});
  EXPECT_EQ(gs::verdict_line(ok),
            "Section 4 verdict: conditions (2.19) HOLD on |phi| <= 85 deg, |v_N| <= 600 m/s, |v_E| <= 600 m/s");
  const gs::BoxReport bad = gs::analyse_box(m, gs::Box{89.5 * kDeg, 600.0, 600.0});
  EXPECT_FALSE(bad.holds);
  const std::string line = gs::verdict_line(bad);
  EXPECT_EQ(line.rfind("Section 4 verdict: conditions (2.19) FAIL on |phi| <= 89.5 deg", 0), 0u) << line;
  EXPECT_NE(line.find("a11 = -"), std::string::npos) << line;
  EXPECT_EQ(top_level(gs::report_json(m, bad)).at("p_min"), "null");
}
