#pragma once
// The plant: the gyrosphere on its stabilised platform, integrated with SUNDIALS CVODE
// over one communication step at a time with the torques and the velocity held
// (zero-order hold). The latitude is integrated alongside so that a piecewise-constant
// velocity is exact.
#include <memory>

#include "gyrocosim/model/gyrosphere.hpp"
#include "gyrocosim/model/types.hpp"

namespace gyrocosim::model {

class Plant {
 public:
  virtual ~Plant() = default;
  virtual const GyroAngles& state() const = 0;
  // Advance from t_k to t_k + dt. `motion` is the vehicle at t_k (lat, vn, ve used);
  // `torques` are held over the step. Throws SingularityError or std::runtime_error
  // (a CVODE failure, with its return code and flag name) and then leaves state() at t_k.
  virtual void advance(const VehicleState& motion, const Torques& torques, double dt) = 0;
};

std::unique_ptr<Plant> make_plant(GyroModel model, const GyroParams& gyro, const EarthParams& earth,
                                  const GyroAngles& initial, const SolverConfig& solver);

}  // namespace gyrocosim::model
