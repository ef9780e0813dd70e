#include "gyrocosim/stability/box_analysis.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "box_search.hpp"
#include "gyrocosim/model/variational.hpp"

namespace gyrocosim::stability {
namespace {

constexpr double kDegToRad = 0.017453292519943295769;
using Quantity = std::function<double(const BoxPoint&)>;

std::vector<Quantity> condition_quantities(const Section2& model) {
  std::vector<Quantity> q;
  for (int j = 0; j < model.condition_count(); ++j) {
    q.push_back([&model, j](const BoxPoint& p) {
      return model.conditions(p.phi, p.vn, p.ve)[static_cast<std::size_t>(j)];
    });
  }
  return q;
}

std::array<double, 4> all_conditions(const Section2& model, const BoxPoint& p) {
  return model.conditions(p.phi, p.vn, p.ve);
}

Extremum single_minimum(const Quantity& f, const Box& box, const SearchSettings& settings) {
  return detail::minimize_all({f}, [&f](const BoxPoint& p) { return std::array<double, 4>{f(p), 0, 0, 0}; },
                              box, settings, false, nullptr)[0];
}

double& axis_of(Box& box, BoxAxis axis) {
  switch (axis) {
    case BoxAxis::phi: return box.phi_max;
    case BoxAxis::vn: return box.vn_max;
    case BoxAxis::ve: return box.ve_max;
  }
  return box.phi_max;
}

Section2 with_s(const Section2& model, double s) {
  return Section2(model.gyro(), model.gains(), model.earth(), s,
                  model.single_rotor() ? model::GyroModel::single_rotor : model::GyroModel::two_rotor);
}

}  // namespace

Extremum minimize_over_box(const std::function<double(const BoxPoint&)>& f, const Box& box,
                           const SearchSettings& settings) {
  return single_minimum(f, box, settings);
}

std::vector<Extremum> condition_minima(const Section2& model, const Box& box, const SearchSettings& settings) {
  return detail::minimize_all(condition_quantities(model),
                              [&model](const BoxPoint& p) { return all_conditions(model, p); }, box, settings,
                              false, nullptr);
}

bool conditions_hold(const Section2& model, const Box& box, const SearchSettings& settings) {
  bool stopped = false;
  const auto minima = detail::minimize_all(condition_quantities(model),
                                           [&model](const BoxPoint& p) { return all_conditions(model, p); },
                                           box, settings, true, &stopped);
  if (stopped) return false;
  for (const Extremum& e : minima) {
    if (!(e.value > 0.0)) return false;
  }
  return true;
}

BoxLimit largest_box(const Section2& model, const Box& box, BoxAxis axis, const SearchSettings& settings) {
  const double cap = axis == BoxAxis::phi ? kPhiCapDeg * kDegToRad : kSpeedCap;
  // Bisection down to ~1e-6 deg in phi and 1e-4 m/s in speed: far below the grid's own accuracy.
  const double tolerance = axis == BoxAxis::phi ? 1e-8 : 1e-4;
  Box trial = box;
  double& size = axis_of(trial, axis);
  size = 0.0;
  if (!conditions_hold(model, trial, settings)) return {std::nullopt, false};
  size = cap;
  if (conditions_hold(model, trial, settings)) return {cap, true};
  double lo = 0.0, hi = cap;
  while (hi - lo > tolerance) {
    size = 0.5 * (lo + hi);
    if (conditions_hold(model, trial, settings)) {
      lo = size;
    } else {
      hi = size;
    }
  }
  return {lo, false};
}

std::optional<Extremum> smallest_p(const Section2& model, const Box& box, const SearchSettings& settings) {
  if (model.single_rotor() || !conditions_hold(model, box, settings)) return std::nullopt;
  // Maximise the pointwise threshold: minimise its negative.
  const Quantity minus_threshold = [&model](const BoxPoint& p) {
    return -Section2::p_threshold(model.form_216(p.phi, p.vn, p.ve));
  };
  Extremum e = single_minimum(minus_threshold, box, settings);
  e.value = -e.value;
  return e;
}

std::optional<SInterval> admissible_s(const Section2& model, const Box& box, const SearchSettings& settings) {
  const double bound = s_lower_bound_26(model.H(), model.gains());
  if (!(bound > 0.0)) return std::nullopt;  // mu = 0: eps1 = 0 and a11 = -f1 fails at v_N = 0
  // s = bound (1 + 10^t): t resolves both the neighbourhood of the (2.6) bound and large s.
  const double t_lo = -6.0, t_hi = std::log10(kSCapFactor - 1.0);
  const int n = static_cast<int>(std::ceil((t_hi - t_lo) * 15.0)) + 1;
  const auto s_of = [&](double t) { return bound * (1.0 + std::pow(10.0, t)); };
  const auto holds_at = [&](double t) { return conditions_hold(with_s(model, s_of(t)), box, settings); };

  std::vector<double> ts(static_cast<std::size_t>(n));
  std::vector<bool> ok(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    ts[static_cast<std::size_t>(k)] = t_lo + (t_hi - t_lo) * k / (n - 1);
    ok[static_cast<std::size_t>(k)] = holds_at(ts[static_cast<std::size_t>(k)]);
  }
  // Runs of admissible grid points; choose the one containing the model's s, else the widest.
  const double t_model = std::log10(model.s() / bound - 1.0);
  int runs = 0, best_first = -1, best_last = -1;
  bool best_contains_model = false;
  for (int k = 0; k < n;) {
    if (!ok[static_cast<std::size_t>(k)]) {
      ++k;
      continue;
    }
    int last = k;
    while (last + 1 < n && ok[static_cast<std::size_t>(last + 1)]) ++last;
    ++runs;
    const double lo_t = k > 0 ? ts[static_cast<std::size_t>(k - 1)] : -std::numeric_limits<double>::infinity();
    const double hi_t = last + 1 < n ? ts[static_cast<std::size_t>(last + 1)] : std::numeric_limits<double>::infinity();
    const bool contains = t_model > lo_t && t_model < hi_t;
    if (best_first < 0 || (contains && !best_contains_model) ||
        (contains == best_contains_model && last - k > best_last - best_first)) {
      best_first = k;
      best_last = last;
      best_contains_model = contains;
    }
    k = last + 1;
  }
  if (runs == 0) return std::nullopt;

  const auto refine = [&](double good, double bad) {
    while (std::abs(good - bad) > 1e-7) {
      const double mid = 0.5 * (good + bad);
      (holds_at(mid) ? good : bad) = mid;
    }
    return good;
  };
  SInterval out;
  out.runs = runs;
  const auto first = static_cast<std::size_t>(best_first), last = static_cast<std::size_t>(best_last);
  out.lo = s_of(best_first > 0 ? refine(ts[first], ts[first - 1]) : ts[first]);
  out.hi_at_cap = best_last == n - 1;
  out.hi = s_of(out.hi_at_cap ? ts[last] : refine(ts[last], ts[last + 1]));
  return out;
}

Extremum max_real_eigenvalue(const Section2& model, const Box& box, const SearchSettings& settings) {
  const Quantity minus_max_real = [&model](const BoxPoint& p) {
    double worst = -std::numeric_limits<double>::infinity();
    if (model.single_rotor()) {
      const Eigen::Matrix2d a =
          model::single_rotor_variational_matrix(model.gyro(), model.earth(), model.gains(), p.phi, p.vn, p.ve);
      const Eigen::EigenSolver<Eigen::Matrix2d> solver(a, /*computeEigenvectors=*/false);
      if (solver.info() != Eigen::Success) {
        throw std::runtime_error("stability: Eigen::EigenSolver did not converge on (3.2)");
      }
      const Eigen::Vector2cd ev = solver.eigenvalues();
      for (int i = 0; i < 2; ++i) worst = std::max(worst, ev(i).real());
    } else {
      const Eigen::Vector4cd ev = model::frozen_eigenvalues(
          model::variational_matrix(model.gyro(), model.earth(), model.gains(), p.phi, p.vn, p.ve));
      for (int i = 0; i < 4; ++i) worst = std::max(worst, ev(i).real());
    }
    return -worst;
  };
  Extremum e = single_minimum(minus_max_real, box, settings);
  e.value = -e.value;
  return e;
}

BoxReport analyse_box(const Section2& model, const Box& box, const SearchSettings& settings) {
  BoxReport r;
  r.box = box;
  r.single_rotor = model.single_rotor();
  r.minima = condition_minima(model, box, settings);
  r.holds = true;
  for (const Extremum& e : r.minima) r.holds = r.holds && e.value > 0.0;
  r.max_phi = largest_box(model, box, BoxAxis::phi, settings);
  r.max_vn = largest_box(model, box, BoxAxis::vn, settings);
  r.max_ve = largest_box(model, box, BoxAxis::ve, settings);
  r.p_min = smallest_p(model, box, settings);
  r.s_interval = admissible_s(model, box, settings);
  r.max_real_eig = max_real_eigenvalue(model, box, settings);
  return r;
}

}  // namespace gyrocosim::stability
