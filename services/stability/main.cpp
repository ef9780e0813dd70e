// gyro-stability: the sufficient stability conditions of section 2 over the box of section 4.
//   gyro-stability SCENARIO.yaml [--phi-max DEG] [--vn-max M_S] [--ve-max M_S] [--json] [--png FILE]
//   gyro-stability SCENARIO.yaml --point PHI_DEG V_N V_E
// Exit codes: config/exit_codes.hpp (0 with the analysis, whether or not the conditions
// hold; 1 for bad arguments, a bad scenario file or a failed output).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/config/exit_codes.hpp"
#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/config/json.hpp"
#include "gyrocosim/stability/box_analysis.hpp"
#include "gyrocosim/stability/certificate.hpp"
#include "gyrocosim/stability/report.hpp"

namespace {

namespace gc = gyrocosim::config;
namespace gs = gyrocosim::stability;

constexpr double kDegToRad = 0.017453292519943295769;

constexpr const char* kUsage =
    "usage: gyro-stability SCENARIO.yaml [--phi-max DEG] [--vn-max M_S] [--ve-max M_S] [--json] [--png FILE]\n"
    "       gyro-stability SCENARIO.yaml --point PHI_DEG V_N V_E\n"
    "  Evaluates the sufficient stability conditions (2.19) of Roitenberg (1965) ((3.3) for a\n"
    "  single-rotor gyrosphere) over |phi| <= phi_max, |v_N| <= vn_max, |v_E| <= ve_max.\n"
    "  Reads the sections earth (optional), gyrosphere, correction and stability; the options\n"
    "  override the stability section's box. --json prints one JSON object; --png writes a map\n"
    "  of the admissible region in (phi, v_N). For a single rotor a33_star and min_delta_star\n"
    "  are null. --point evaluates the conditions at one point (as each run's stability certificate\n"
    "  does at every step) and prints {holds, a11, delta, a33_star, delta_star} as JSON.\n"
    "  Exit 0 whether the conditions hold or not (see the verdict line, or the JSON key holds).\n";

struct UsageError {
  std::string message;
};

struct Point {
  double phi_deg = 0.0, vn = 0.0, ve = 0.0;
};

struct Options {
  std::string scenario;
  std::optional<Point> point;
  std::optional<double> phi_max_deg, vn_max, ve_max;
  bool json = false;
  std::string png;
};

// A finite number, e.g. a signed coordinate of --point.
double parse_signed(const std::string& arg, const char* text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    throw UsageError{arg + " " + text + ": expected a finite number"};
  }
  return v;
}

// A finite number in [0, hi) (hi = +inf: any finite number >= 0).
double parse_number(const std::string& arg, const char* text, double hi, const char* range) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(v) || !(v >= 0.0) || !(v < hi)) {
    throw UsageError{arg + " " + text + ": expected a number in " + range};
  }
  return v;
}

Options parse_args(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> const char* {
      if (i + 1 >= argc) throw UsageError{a + ": missing value"};
      return argv[++i];
    };
    if (a == "--json") {
      o.json = true;
    } else if (a == "--phi-max") {
      o.phi_max_deg = parse_number(a, value(), 90.0, "[0, 90) deg");
    } else if (a == "--vn-max") {
      o.vn_max = parse_number(a, value(), HUGE_VAL, "[0, inf) m/s");
    } else if (a == "--ve-max") {
      o.ve_max = parse_number(a, value(), HUGE_VAL, "[0, inf) m/s");
    } else if (a == "--point") {
      Point p;
      p.phi_deg = parse_signed(a, value());
      if (!(std::fabs(p.phi_deg) < 90.0)) throw UsageError{a + " " + argv[i] + ": phi must be in (-90, 90) deg"};
      p.vn = parse_signed(a, value());
      p.ve = parse_signed(a, value());
      o.point = p;
    } else if (a == "--png") {
      o.png = value();
      if (o.png.empty()) throw UsageError{"--png: empty file name"};
    } else if (a.size() > 1 && a[0] == '-') {
      throw UsageError{a + ": unknown option"};
    } else if (o.scenario.empty()) {
      o.scenario = a;
    } else {
      throw UsageError{a + ": only one scenario file may be given (already have " + o.scenario + ")"};
    }
  }
  if (o.scenario.empty()) throw UsageError{"SCENARIO.yaml: missing scenario file"};
  if (o.point && (o.phi_max_deg || o.vn_max || o.ve_max || o.json || !o.png.empty())) {
    throw UsageError{"--point: evaluates one point and prints JSON; it takes no box, --json or --png"};
  }
  return o;
}

// The section-2 analysis is of the law (1.2)-(1.3) only (single_rotor: its section-3 restriction).
void check_law(const gc::Scenario& s) {
  const std::string why = gs::section2_not_covered(s.correction.law, s.gyrosphere.model);
  if (!why.empty()) throw gc::ConfigError(s.source + ": " + why);
}

// --point: the conditions at one point, as every run's stability certificate evaluates them.
std::string point_json(const gs::Section2& model, double phi_deg, double vn, double ve) {
  const gs::PointConditions p = gs::evaluate_point(model, phi_deg * kDegToRad, vn, ve);
  const auto q = [&](int j) {
    return j < model.condition_count() ? gc::json_number(p.q[static_cast<std::size_t>(j)]) : std::string("null");
  };
  return std::string("{\"holds\": ") + (p.holds ? "true" : "false") + ", \"a11\": " + q(gs::kA11) +
         ", \"delta\": " + q(gs::kDelta) + ", \"a33_star\": " + q(gs::kA33Star) +
         ", \"delta_star\": " + q(gs::kDeltaStar) + "}";
}

int run(const Options& o) {
  const gc::Scenario s = gc::load_scenario(o.scenario, gc::kGyrosphere | gc::kCorrection | gc::kStability);
  check_law(s);
  std::optional<gs::Section2> model;
  try {
    model.emplace(s.gyrosphere.params, s.correction.gains, s.earth, s.stability.s, s.gyrosphere.model);
  } catch (const gc::ConfigError& e) {
    throw gc::ConfigError(s.source + ": " + e.what());
  }
  if (o.point) {
    std::cout << point_json(*model, o.point->phi_deg, o.point->vn, o.point->ve) << "\n";
    std::cout.flush();
    return std::cout ? gyrocosim::kExitOk : gyrocosim::kExitFailed;
  }
  gs::Box box{s.stability.phi_max, s.stability.vn_max, s.stability.ve_max};
  if (o.phi_max_deg) box.phi_max = *o.phi_max_deg * kDegToRad;
  if (o.vn_max) box.vn_max = *o.vn_max;
  if (o.ve_max) box.ve_max = *o.ve_max;

  const gs::BoxReport report = gs::analyse_box(*model, box);
  if (!o.png.empty()) gs::write_admissible_map_png(*model, report, o.png);
  if (o.json) {
    std::cout << gs::report_json(*model, report) << "\n";
  } else {
    std::cout << gs::report_table(*model, report, s.name + " (" + s.source + ")");
    if (!o.png.empty()) std::cout << "Map of the admissible region: " << o.png << "\n";
  }
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "gyro-stability: cannot write the output\n";
    return gyrocosim::kExitFailed;
  }
  return gyrocosim::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return gyrocosim::kExitOk;
      }
    }
    options = parse_args(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "gyro-stability: usage error: " << e.message << "\n" << kUsage;
    return gyrocosim::kExitUsage;
  }
  try {
    return run(options);
  } catch (const gc::ConfigError& e) {
    std::cerr << "gyro-stability: " << e.what() << "\n";
    return gyrocosim::kExitFailed;
  } catch (const std::exception& e) {
    std::cerr << "gyro-stability: error: " << e.what() << "\n";
    return gyrocosim::kExitFailed;
  }
}
