#pragma once
// The vehicle's motion from the scenario's legs, in closed form at every step:
// within a leg v_N and v_E are constant, so phi is linear in t and the longitude
// follows from lon' = v_E / (R cos phi) exactly.
#include <cstdint>
#include <vector>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/model/types.hpp"

namespace gyrocosim::trajectory {

class Trajectory {
 public:
  // Validates that the legs cover the run and keep |lat| < 90 deg (config::ConfigError).
  explicit Trajectory(const config::Scenario& scenario);
  // The true motion at t_k = k dt; the velocity is that of the leg flown over [t_k, t_k + dt).
  model::VehicleState at(std::int64_t step) const;
  std::int64_t steps() const { return steps_; }

 private:
  struct LegStart {
    std::int64_t first_step;
    model::VehicleState state;  // at the leg's first step
  };
  model::EarthParams earth_;
  std::int64_t dt_ns_ = 0;
  std::int64_t steps_ = 0;
  std::vector<LegStart> legs_;
};

// What the instruments report for the true motion, with the scenario's errors.
model::Instruments instruments(const model::VehicleState& truth, const config::InstrumentErrors& errors);

}  // namespace gyrocosim::trajectory
