#pragma once
// The vehicle's motion at every step: from the scenario's legs (a leg of constant speed and
// course in closed form: v_N and v_E are constant, so phi is linear in t and the longitude
// follows from lon' = v_E / (R cos phi) exactly; a manoeuvring leg as tracks::LegMotion),
// played back from a recorded vehicle.csv, or resampled from a recorded NMEA or GPX track.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/model/types.hpp"
#include "gyrocosim/tracks/leg.hpp"

namespace gyrocosim::trajectory {

class Trajectory {
 public:
  // Validates that the legs (or the recording) cover the run and keep |lat| < 90 deg;
  // throws config::ConfigError naming the file, line and column otherwise.
  explicit Trajectory(const config::Scenario& scenario);
  // The true motion at t_k = k dt; the velocity is that of the leg flown over [t_k, t_k + dt).
  model::VehicleState at(std::int64_t step) const;
  std::int64_t steps() const { return steps_; }
  // What the instruments report at step k, `truth` being at(k): as the free function below,
  // except that a recorded track's speed log (when it has one) replaces the true speed.
  model::Instruments instruments(std::int64_t step, const model::VehicleState& truth,
                                 const config::InstrumentErrors& errors) const;

 private:
  struct LegStart {
    std::int64_t first_step;
    model::VehicleState state;                // at the leg's first step
    std::optional<tracks::LegMotion> motion;  // a manoeuvring leg (turn or acceleration)
  };
  model::EarthParams earth_;
  std::int64_t dt_ns_ = 0;
  std::int64_t steps_ = 0;
  std::vector<LegStart> legs_;
  std::vector<model::VehicleState> replay_;  // one row per step when playing back
  std::shared_ptr<const tracks::Track> track_;  // a recorded track
};

// Reads a vehicle.csv of the run-directory contract; `dt_ns` and `steps` are the run's.
std::vector<model::VehicleState> read_vehicle_csv(const std::string& path, std::int64_t dt_ns,
                                                  std::int64_t steps);

// What the instruments report for the true motion, with the scenario's errors.
model::Instruments instruments(const model::VehicleState& truth, const config::InstrumentErrors& errors);

}  // namespace gyrocosim::trajectory
