#pragma once
// Section 4: the conditions (2.19) (single rotor: (3.3)) over the box
// |phi| <= phi_m, |v_N| <= v_Nm, |v_E| <= v_Em, and how far the box and s can be pushed.
#include <functional>
#include <optional>
#include <vector>

#include "gyrocosim/stability/section2.hpp"

namespace gyrocosim::stability {

struct Box {
  double phi_max = 0.0;  // phi_m [rad], < 90 deg
  double vn_max = 0.0;   // v_Nm [m/s]
  double ve_max = 0.0;   // v_Em [m/s]
};

struct BoxPoint {
  double phi = 0.0;  // [rad]
  double vn = 0.0;   // [m/s]
  double ve = 0.0;   // [m/s]
};

struct Extremum {
  double value = 0.0;
  BoxPoint at;
};

// The search: a grid over the box that includes its corners, edges, faces and centre (odd
// counts), then a bound-constrained compass search from the lowest few grid local minima.
struct SearchSettings {
  int phi_points = 41;
  int vn_points = 21;
  int ve_points = 21;
  int refine_starts = 3;        // grid local minima refined per quantity
  double refine_tolerance = 1e-10;  // final step, as a fraction of the box half-width
};

// Caps for the largest-box searches: phi is capped below the 90 deg singularity; speeds at
// 10 km/s, above orbital speed, where "vehicle over the Earth" stops meaning anything.
constexpr double kPhiCapDeg = 89.9;
constexpr double kSpeedCap = 10000.0;  // [m/s]

// Minimum of f over the box (f may be any smooth function of the point).
Extremum minimize_over_box(const std::function<double(const BoxPoint&)>& f, const Box& box,
                           const SearchSettings& settings = {});

// Minima of the 2 or 4 quantities of (2.19) over the box.
std::vector<Extremum> condition_minima(const Section2& model, const Box& box, const SearchSettings& settings = {});
// All the conditions hold (strictly) on the whole box. Stops at the first grid failure.
bool conditions_hold(const Section2& model, const Box& box, const SearchSettings& settings = {});

// The largest box size along one axis (others fixed) for which the conditions hold, by
// bisection on [0, cap]. nullopt: they fail already at size 0. at_cap: they hold at the cap.
struct BoxLimit {
  std::optional<double> value;  // phi in rad, speeds in m/s
  bool at_cap = false;
};
enum class BoxAxis { phi, vn, ve };
BoxLimit largest_box(const Section2& model, const Box& box, BoxAxis axis, const SearchSettings& settings = {});

// sup over the box of the p above which the last inequality of (2.18) holds (p_threshold);
// nullopt when the two-rotor conditions (2.19) fail on the box (or for the single rotor).
std::optional<Extremum> smallest_p(const Section2& model, const Box& box, const SearchSettings& settings = {});

// The interval of s (within (2.6)) for which all the conditions hold on the box: the run of
// admissible s that contains the model's s (else the widest run), found on a log grid of s
// from the (2.6) bound to kSCapFactor times it and refined by bisection.
constexpr double kSCapFactor = 1e8;
struct SInterval {
  double lo = 0.0, hi = 0.0;
  bool hi_at_cap = false;
  int runs = 0;  // how many separate admissible runs the log grid saw
};
std::optional<SInterval> admissible_s(const Section2& model, const Box& box, const SearchSettings& settings = {});

// The largest real part of the frozen-time eigenvalues of (1.7) ((3.2) for the single rotor).
Extremum max_real_eigenvalue(const Section2& model, const Box& box, const SearchSettings& settings = {});

struct BoxReport {
  Box box;
  bool single_rotor = false;
  std::vector<Extremum> minima;  // a11, Delta[, a33*, Delta*]
  bool holds = false;
  BoxLimit max_phi, max_vn, max_ve;
  std::optional<Extremum> p_min;
  std::optional<SInterval> s_interval;
  Extremum max_real_eig;
};
BoxReport analyse_box(const Section2& model, const Box& box, const SearchSettings& settings = {});

}  // namespace gyrocosim::stability
