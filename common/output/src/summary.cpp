#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "gyrocosim/config/json.hpp"
#include "gyrocosim/model/time.hpp"
#include "gyrocosim/output/run_directory.hpp"

namespace gyrocosim::output {

namespace {
constexpr double kRadToDeg = 57.295779513082320876;
}

std::string program_version() { return GYROCOSIM_VERSION; }

void AlphaTracker::add(double t, double alpha) {
  const double a = std::fabs(alpha);
  if (first_) {
    first_ = false;
    alpha0_ = a;
  }
  max_abs_ = std::max(max_abs_, a);
  last_ = alpha;
  if (alpha0_ == 0.0) return;
  if (!t_1e_ && a <= alpha0_ / std::exp(1.0)) t_1e_ = t;
  if (a >= 0.01 * alpha0_) {
    above_1pct_ = true;
    settle_t_.reset();
  } else if (above_1pct_) {
    above_1pct_ = false;
    settle_t_ = t;
  }
}

AlphaStats AlphaTracker::stats() const {
  AlphaStats s;
  s.max_abs_alpha_deg = max_abs_ * kRadToDeg;
  s.final_alpha_deg = last_ * kRadToDeg;
  s.t_1e_s = t_1e_;
  s.t_1pct_settle_s = settle_t_;
  return s;
}

double RunSummary::simulated_s(std::int64_t dt_ns) const { return model::step_time_s(std::max<std::int64_t>(last_step, 0), dt_ns); }

std::string summary_json(const config::Scenario& scenario, const RunSummary& r) {
  using config::json_number;
  using config::json_quote;
  std::ostringstream o;
  o << "{\n  \"scenario\": " << json_quote(scenario.name) << ",\n  \"program\": \"gyrocosim\""
    << ",\n  \"version\": " << json_quote(program_version()) << ",\n  \"mode\": " << json_quote(r.mode)
    << ",\n  \"status\": " << json_quote(r.status);
  o << ",\n  \"error\": " << (r.error.empty() ? "null" : json_quote(r.error));
  const double simulated_s = r.simulated_s(scenario.cosim.dt_ns);
  o << ",\n  \"steps\": " << r.steps << ",\n  \"rows\": " << r.rows() << ",\n  \"last_step\": " << r.last_step
    << ",\n  \"simulated_s\": " << json_number(simulated_s) << ",\n  \"wall_s\": " << json_number(r.wall_s)
    << ",\n  \"real_time_factor\": " << json_number(r.wall_s > 0.0 ? simulated_s / r.wall_s : NAN);
  o << ",\n  \"samples_per_topic\": {";
  bool first = true;
  for (const auto& kv : r.samples_per_topic) {
    o << (first ? "" : ", ") << json_quote(kv.first) << ": " << kv.second;
    first = false;
  }
  o << "}";
  o << ",\n  \"max_abs_alpha_deg\": " << json_number(r.alpha.max_abs_alpha_deg)
    << ",\n  \"final_alpha_deg\": " << json_number(r.alpha.final_alpha_deg)
    << ",\n  \"t_1e_s\": " << json_number(r.alpha.t_1e_s)
    << ",\n  \"t_1pct_settle_s\": " << json_number(r.alpha.t_1pct_settle_s);
  o << ",\n  \"stability_certificate\": " << stability::certificate_json(r.certificate);
  o << ",\n  \"configuration\": " << config::resolved_json(scenario) << ",\n  \"scenario_yaml\": "
    << json_quote(scenario.yaml_text) << "\n}\n";
  return o.str();
}

void write_summary(const std::string& dir, const config::Scenario& scenario, const RunSummary& r) {
  const std::string text = summary_json(scenario, r);
  // Write beside, then rename: a reader never sees a half-written summary.
  const std::string path = dir + "/summary.json";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(tmp + ": cannot write the summary");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot rename the summary");
}

}  // namespace gyrocosim::output
