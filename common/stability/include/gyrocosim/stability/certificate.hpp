#pragma once
// The stability certificate of a run: the sufficient conditions (2.19) of section 2 ((3.3)
// for the single rotor) evaluated at every step's (phi, v_N, v_E), with the run's gyrosphere
// and law constants: the same Section2 code gyro-stability minimises over a box, at a point.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/model/types.hpp"
#include "gyrocosim/stability/section2.hpp"

namespace gyrocosim::stability {

// Empty when section 2 analyses this law on this gyrosphere: the law (1.2)-(1.3)
// (roitenberg1965), or on the single rotor its section-3 restriction (single_rotor).
// Otherwise why not (speed_uncorrected drops v from (1.2)-(1.3), so its
// closed loop is not (1.7); a plugin is any law at all).
std::string section2_not_covered(const std::string& law, model::GyroModel kind);

// (2.19) at one point: each condition's quantity (positive = holds); a33_star and delta_star
// are 0 and not part of the verdict for the single rotor ((3.3) has two conditions).
struct PointConditions {
  Conditions219 q{};
  bool holds = false;  // every quantity of the model's condition_count() strictly > 0
};
PointConditions evaluate_point(const Section2& model, double lat, double vn, double ve);

// Consecutive steps outside the certified region: from the first one's t to the last one's.
struct OutsideInterval {
  double from_t_s = 0.0, to_t_s = 0.0;
  std::int64_t steps = 0;
};

struct MinMargin {
  Conditions219 value{};  // each quantity's least value over the steps (single rotor: 2 used)
  double at_t_s = 0.0;    // when the tightest of them reached it (see CertificateTracker)
};

struct Certificate {
  bool applies = false;
  std::string not_covered;  // why it does not apply (not in summary.json; for messages)
  bool single_rotor = false;
  std::int64_t steps_evaluated = 0;
  bool holds_at_every_step = false;  // applies, at least one step, and no step outside
  std::int64_t steps_outside = 0;
  std::optional<double> first_outside_t_s;
  std::optional<MinMargin> min_margin;  // nullopt before any step
  std::vector<OutsideInterval> outside;  // the first kMaxIntervals of them
  std::int64_t intervals_outside = 0;    // all of them
};

// Accumulates the certificate step by step (steps in order, nothing kept per step), like
// output::AlphaTracker. When the law is not covered, or the run's constants leave the
// construction of section 2 undefined ((2.6) on stability.s, (2.7) on gyrosphere.kappa, or
// 0 < eps < 90 deg for the two-rotor gyrosphere), the certificate does not apply and add()
// does nothing. min_margin.at_t_s is the time of the minimum of the quantity that came
// closest to failing, the quantities compared as rates [1/s]: a11 and a33* as they are,
// Delta and Delta* [1/s^2] through sign(x) sqrt(|x|); the earliest such step on a tie.
class CertificateTracker {
 public:
  static constexpr std::size_t kMaxIntervals = 1000;  // enough to shade; the count is exact

  explicit CertificateTracker(const config::Scenario& scenario);
  void add(double t, const model::VehicleState& vehicle);
  const Certificate& certificate() const { return c_; }

 private:
  std::optional<Section2> model_;
  Certificate c_;
  std::array<double, 4> at_t_{};  // when each quantity reached its minimum
  bool previous_outside_ = false;
};

// summary.json's stability_certificate object (one line).
std::string certificate_json(const Certificate& c);

}  // namespace gyrocosim::stability
