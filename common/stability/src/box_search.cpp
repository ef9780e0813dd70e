// Grid + compass-search minimisation over the box |phi| <= phi_m, |v_N| <= v_Nm, |v_E| <= v_Em.
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "box_search.hpp"

namespace gyrocosim::stability::detail {
namespace {

constexpr double kRadToDeg = 57.295779513082320876798;

// n equally spaced points on [-half, half] with exact endpoints and, for odd n, an exact 0.
std::vector<double> axis_points(double half, int n) {
  if (!(half > 0.0) || n <= 1) return {0.0};
  if (n % 2 == 0) ++n;  // keep the centre on the grid
  std::vector<double> pts(static_cast<std::size_t>(n));
  const int mid = n / 2;
  for (int i = 0; i < n; ++i) pts[static_cast<std::size_t>(i)] = half * static_cast<double>(i - mid) / mid;
  return pts;
}

std::array<double, 3> half_widths(const Box& box) { return {box.phi_max, box.vn_max, box.ve_max}; }

BoxPoint to_point(const std::array<double, 3>& x) { return {x[0], x[1], x[2]}; }

struct Grid {
  std::array<std::vector<double>, 3> axes;
  std::size_t size() const { return axes[0].size() * axes[1].size() * axes[2].size(); }
  std::array<std::size_t, 3> index(std::size_t flat) const {
    const std::size_t n2 = axes[2].size(), n1 = axes[1].size();
    return {flat / (n1 * n2), (flat / n2) % n1, flat % n2};
  }
  std::size_t flat(const std::array<std::size_t, 3>& i) const {
    return (i[0] * axes[1].size() + i[1]) * axes[2].size() + i[2];
  }
  std::array<double, 3> coords(std::size_t flat_index) const {
    const auto i = index(flat_index);
    return {axes[0][i[0]], axes[1][i[1]], axes[2][i[2]]};
  }
};

Grid make_grid(const Box& box, const SearchSettings& s) {
  return Grid{{axis_points(box.phi_max, s.phi_points), axis_points(box.vn_max, s.vn_points),
               axis_points(box.ve_max, s.ve_points)}};
}

// Grid points that are no higher than any of their (up to 26) neighbours, lowest first.
std::vector<std::size_t> grid_local_minima(const Grid& g, const std::vector<double>& v, int keep) {
  std::vector<std::size_t> minima;
  for (std::size_t k = 0; k < g.size(); ++k) {
    const auto c = g.index(k);
    bool is_min = true;
    for (int d0 = -1; d0 <= 1 && is_min; ++d0) {
      for (int d1 = -1; d1 <= 1 && is_min; ++d1) {
        for (int d2 = -1; d2 <= 1 && is_min; ++d2) {
          const std::array<int, 3> d{d0, d1, d2};
          std::array<std::size_t, 3> n{};
          bool inside = true;
          for (int a = 0; a < 3; ++a) {
            const long j = static_cast<long>(c[static_cast<std::size_t>(a)]) + d[static_cast<std::size_t>(a)];
            if (j < 0 || j >= static_cast<long>(g.axes[static_cast<std::size_t>(a)].size())) inside = false;
            n[static_cast<std::size_t>(a)] = static_cast<std::size_t>(j);
          }
          if (inside && v[g.flat(n)] < v[k]) is_min = false;
        }
      }
    }
    if (is_min) minima.push_back(k);
  }
  std::stable_sort(minima.begin(), minima.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  if (minima.size() > static_cast<std::size_t>(keep)) minima.resize(static_cast<std::size_t>(keep));
  return minima;
}

// Bound-constrained compass search from x0: try +-step along each free axis (clamped to the
// box), move on any improvement, halve the step when none; deterministic.
Extremum compass_search(const std::function<double(const BoxPoint&)>& f, const Box& box,
                        const std::array<double, 3>& x0, double f0, const Grid& g, const SearchSettings& s) {
  const auto half = half_widths(box);
  std::array<double, 3> x = x0;
  double fx = f0;
  // Start from the grid spacing, as a fraction of the half-width.
  double step = 1.0;
  for (int a = 0; a < 3; ++a) {
    const auto n = g.axes[static_cast<std::size_t>(a)].size();
    if (n > 1) step = std::min(step, 2.0 / static_cast<double>(n - 1));
  }
  int evaluations = 0;
  const int max_evaluations = 5000;
  while (step > s.refine_tolerance && evaluations < max_evaluations) {
    bool moved = false;
    for (std::size_t a = 0; a < 3; ++a) {
      if (!(half[a] > 0.0)) continue;
      for (const double sign : {1.0, -1.0}) {
        std::array<double, 3> y = x;
        y[a] = std::clamp(x[a] + sign * step * half[a], -half[a], half[a]);
        if (y[a] == x[a]) continue;
        const double fy = checked(f, to_point(y));
        ++evaluations;
        if (fy < fx) {
          x = y;
          fx = fy;
          moved = true;
          break;
        }
      }
    }
    if (!moved) step *= 0.5;
  }
  return {fx, to_point(x)};
}

}  // namespace

void throw_nan(const BoxPoint& p) {
  std::ostringstream msg;
  msg << "stability: NaN in the box search at phi = " << p.phi * kRadToDeg << " deg, v_N = " << p.vn
      << " m/s, v_E = " << p.ve << " m/s";
  throw std::runtime_error(msg.str());
}

double checked(const std::function<double(const BoxPoint&)>& f, const BoxPoint& p) {
  const double v = f(p);
  if (std::isnan(v)) throw_nan(p);
  return v;
}

std::vector<Extremum> minimize_all(const std::vector<std::function<double(const BoxPoint&)>>& quantities,
                                   const std::function<std::array<double, 4>(const BoxPoint&)>& all_at_once,
                                   const Box& box, const SearchSettings& settings, bool stop_at_non_positive,
                                   bool* stopped) {
  const Grid g = make_grid(box, settings);
  const std::size_t m = quantities.size();
  // Reused across calls: the bisections evaluate hundreds of boxes, and a fresh ~0.5 MB
  // allocation each time costs more in page faults than the evaluation itself.
  thread_local std::vector<std::vector<double>> values;
  values.resize(m);
  for (auto& v : values) v.resize(g.size());
  if (stopped) *stopped = false;
  for (std::size_t k = 0; k < g.size(); ++k) {
    const BoxPoint p = to_point(g.coords(k));
    const std::array<double, 4> v = all_at_once(p);
    for (std::size_t j = 0; j < m; ++j) {
      if (std::isnan(v[j])) throw_nan(p);
      values[j][k] = v[j];
      if (stop_at_non_positive && !(v[j] > 0.0)) {
        if (stopped) *stopped = true;
        return {};
      }
    }
  }
  std::vector<Extremum> result;
  for (std::size_t j = 0; j < m; ++j) {
    Extremum best{values[j][0], to_point(g.coords(0))};
    for (const std::size_t k : grid_local_minima(g, values[j], settings.refine_starts)) {
      const Extremum e = compass_search(quantities[j], box, g.coords(k), values[j][k], g, settings);
      if (e.value < best.value) best = e;
    }
    result.push_back(best);
  }
  return result;
}

}  // namespace gyrocosim::stability::detail
