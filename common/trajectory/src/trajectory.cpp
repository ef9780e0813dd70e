#include "gyrocosim/trajectory/trajectory.hpp"

#include <cmath>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/model/time.hpp"

namespace gyrocosim::trajectory {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;

// Flies a leg at constant v_N, v_E for `elapsed` seconds from `start`, in closed form:
// phi is linear in t, and d lon / d phi = (v_E / v_N) sec(phi) integrates to
// atanh(sin phi). That difference cancels badly for a tiny change of latitude: there the
// midpoint rule, whose error O(dlat^3) is below rounding for |dlat| < 1e-6 rad, is used.
model::VehicleState fly(const model::VehicleState& start, const model::EarthParams& earth, double elapsed) {
  model::VehicleState s = start;
  const double dlat = start.vn * elapsed / earth.radius;
  s.lat = start.lat + dlat;
  if (std::fabs(dlat) < 1e-6) {
    s.lon = start.lon + start.ve * elapsed / (earth.radius * std::cos(start.lat + 0.5 * dlat));
  } else {
    s.lon = start.lon + (start.ve / start.vn) * (std::atanh(std::sin(s.lat)) - std::atanh(std::sin(start.lat)));
  }
  return s;
}

}  // namespace

Trajectory::Trajectory(const config::Scenario& scenario)
    : earth_(scenario.earth), dt_ns_(scenario.cosim.dt_ns), steps_(scenario.cosim.steps) {
  const auto& v = scenario.vehicle;
  if (!v.replay_path.empty()) {
    replay_ = read_vehicle_csv(v.replay_path, dt_ns_, steps_);
    return;
  }
  if (v.track) {
    track_ = v.track;  // its length against the run's was checked with the scenario
    return;
  }
  if (v.legs.empty()) throw config::ConfigError(scenario.source + ": vehicle.legs: must not be empty");
  model::VehicleState at_start;
  at_start.lat = v.start_lat;
  at_start.lon = v.start_lon;
  std::int64_t first = 0;
  for (const auto& leg : v.legs) {
    const std::int64_t leg_steps = std::llround(leg.duration * 1e9) / dt_ns_;
    const double leg_s = model::step_time_s(leg_steps, dt_ns_);
    if (leg.manoeuvre()) {
      const tracks::LegKinematics k{at_start.lat, leg.speed, leg.course, leg.acceleration, leg.turn_rate};
      legs_.push_back({first, at_start, tracks::LegMotion(k, at_start.lon, leg_s, earth_)});
      legs_.back().state = legs_.back().motion->at(0.0);
      at_start = legs_.back().motion->at(leg_s);
    } else {
      at_start.speed = leg.speed;
      at_start.course = std::fmod(leg.course + kTwoPi, kTwoPi);
      at_start.vn = leg.speed * std::cos(leg.course);
      at_start.ve = leg.speed * std::sin(leg.course);
      legs_.push_back({first, at_start, std::nullopt});
      at_start = fly(at_start, earth_, leg_s);
    }
    if (!(std::fabs(at_start.lat) < 1.5707963267948966)) {
      throw config::ConfigError(scenario.source + ": vehicle.legs: a leg would take the latitude to +-90 deg");
    }
    first += leg_steps;
  }
  if (first < steps_) {
    throw config::ConfigError(scenario.source + ": vehicle.legs: the legs cover " + std::to_string(first) +
                              " steps but the run has " + std::to_string(steps_));
  }
}

model::VehicleState Trajectory::at(std::int64_t step) const {
  if (!replay_.empty()) return replay_.at(static_cast<std::size_t>(step));
  if (track_) return tracks::sample_track(*track_, model::step_time_s(step, dt_ns_), earth_);
  // The leg flown over [t_k, t_k + dt): the last leg whose first step is <= k.
  std::size_t i = legs_.size() - 1;
  while (i > 0 && legs_[i].first_step > step) --i;
  const LegStart& leg = legs_[i];
  const double elapsed = model::step_time_s(step - leg.first_step, dt_ns_);
  if (leg.motion) return leg.motion->at(elapsed);
  return fly(leg.state, earth_, elapsed);
}

model::Instruments Trajectory::instruments(std::int64_t step, const model::VehicleState& truth,
                                          const config::InstrumentErrors& errors) const {
  if (!track_) return trajectory::instruments(truth, errors);
  // A track's speed log (VHW, VBW) is what the correction computer's log reads.
  model::VehicleState logged = truth;
  logged.speed = tracks::sample_log_speed(*track_, model::step_time_s(step, dt_ns_), truth.speed);
  return trajectory::instruments(logged, errors);
}

model::Instruments instruments(const model::VehicleState& truth, const config::InstrumentErrors& errors) {
  model::Instruments m;
  m.speed = (1.0 + errors.speed_scale) * truth.speed + errors.speed_bias;
  m.lat = truth.lat + errors.lat_bias;
  return m;
}

}  // namespace gyrocosim::trajectory
