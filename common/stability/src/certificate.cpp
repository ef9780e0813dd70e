#include "gyrocosim/stability/certificate.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/config/json.hpp"

namespace gyrocosim::stability {
namespace {

// The quantities compared as rates [1/s]: Delta and Delta* are products of two rates.
double as_rate(int j, double q) {
  if (j == kDelta || j == kDeltaStar) return std::copysign(std::sqrt(std::fabs(q)), q);
  return q;
}

}  // namespace

std::string section2_not_covered(const std::string& law, model::GyroModel kind) {
  // On the single rotor, (1.2)-(1.3) reduce to section 3's law whichever name the file gives.
  const bool single = kind == model::GyroModel::single_rotor;
  if (law == "roitenberg1965" || (single && law == "single_rotor")) return "";
  return "correction.law = " + law + ": section 2 analyses only the law (1.2)-(1.3) (roitenberg1965" +
         (single ? ", or single_rotor" : "") + ")";
}

PointConditions evaluate_point(const Section2& model, double lat, double vn, double ve) {
  PointConditions p;
  p.q = model.conditions(lat, vn, ve);
  p.holds = true;
  for (int j = 0; j < model.condition_count(); ++j) p.holds = p.holds && p.q[static_cast<std::size_t>(j)] > 0.0;
  return p;
}

CertificateTracker::CertificateTracker(const config::Scenario& s) {
  c_.single_rotor = s.gyrosphere.model == model::GyroModel::single_rotor;
  c_.not_covered = section2_not_covered(s.correction.law, s.gyrosphere.model);
  if (!c_.not_covered.empty()) return;
  try {
    model_.emplace(s.gyrosphere.params, s.correction.gains, s.earth, s.stability.s, s.gyrosphere.model);
  } catch (const config::ConfigError& e) {
    // The Lyapunov function of section 2 does not exist for these constants: nothing to certify.
    c_.not_covered = std::string("the construction of section 2 does not exist: ") + e.what();
    return;
  }
  c_.applies = true;
}

void CertificateTracker::add(double t, const model::VehicleState& v) {
  if (!model_) return;
  PointConditions p = evaluate_point(*model_, v.lat, v.vn, v.ve);
  const int n = model_->condition_count();
  for (int j = 0; j < n; ++j) {
    double& q = p.q[static_cast<std::size_t>(j)];
    // A non-finite quantity proves nothing: the step is outside, its margin -inf (null in JSON).
    if (!std::isfinite(q)) {
      q = -std::numeric_limits<double>::infinity();
      p.holds = false;
    }
  }
  ++c_.steps_evaluated;
  if (!c_.min_margin) {
    c_.min_margin = MinMargin{p.q, t};
    at_t_.fill(t);
  } else {
    for (int j = 0; j < n; ++j) {
      const auto i = static_cast<std::size_t>(j);
      if (p.q[i] < c_.min_margin->value[i]) {
        c_.min_margin->value[i] = p.q[i];
        at_t_[i] = t;
      }
    }
  }
  int tightest = 0;
  for (int j = 1; j < n; ++j) {
    const auto i = static_cast<std::size_t>(j);
    if (as_rate(j, c_.min_margin->value[i]) < as_rate(tightest, c_.min_margin->value[static_cast<std::size_t>(tightest)])) {
      tightest = j;
    }
  }
  c_.min_margin->at_t_s = at_t_[static_cast<std::size_t>(tightest)];

  if (!p.holds) {
    ++c_.steps_outside;
    if (!c_.first_outside_t_s) c_.first_outside_t_s = t;
    if (!previous_outside_) {
      ++c_.intervals_outside;
      if (c_.outside.size() < kMaxIntervals) c_.outside.push_back({t, t, 0});
    }
    if (c_.intervals_outside <= static_cast<std::int64_t>(kMaxIntervals)) {
      c_.outside.back().to_t_s = t;
      ++c_.outside.back().steps;
    }
  }
  previous_outside_ = !p.holds;
  c_.holds_at_every_step = c_.steps_outside == 0;
}

std::string certificate_json(const Certificate& c) {
  using config::json_number;
  std::ostringstream o;
  o << "{\"applies\": " << (c.applies ? "true" : "false")
    << ", \"holds_at_every_step\": " << (c.holds_at_every_step ? "true" : "false");
  if (!c.applies) {
    o << ", \"steps_outside\": null, \"first_outside_t_s\": null, \"min_margin\": null}";
    return o.str();
  }
  o << ", \"steps_outside\": " << c.steps_outside << ", \"first_outside_t_s\": " << json_number(c.first_outside_t_s)
    << ", \"min_margin\": ";
  if (!c.min_margin) {
    o << "null}";
    return o.str();
  }
  const Conditions219& m = c.min_margin->value;
  // (3.3) has no a33*, Delta*: null for the single rotor, as in gyro-stability's report.
  const auto star = [&](int j) { return c.single_rotor ? std::string("null") : json_number(m[static_cast<std::size_t>(j)]); };
  o << "{\"a11\": " << json_number(m[kA11]) << ", \"delta\": " << json_number(m[kDelta])
    << ", \"a33_star\": " << star(kA33Star) << ", \"delta_star\": " << star(kDeltaStar)
    << ", \"at_t_s\": " << json_number(c.min_margin->at_t_s) << "}}";
  return o.str();
}

}  // namespace gyrocosim::stability
