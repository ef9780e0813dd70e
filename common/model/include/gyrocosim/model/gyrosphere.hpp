#pragma once
// The equations of motion (1.1) of the gyrosphere, solved for the rates (MODEL.md).
#include <stdexcept>
#include <string>

#include "gyrocosim/model/types.hpp"

namespace gyrocosim::model {

// The plant reached a point where (1.1) cannot be solved for the rates
// (cos beta = 0, sin(eps - delta) = 0, cos(eps - delta) = 0 i.e. H* = 0, |phi| = 90 deg,
// a non-finite input): never integrate into a NaN.
class SingularityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GyroRates {
  double alpha = 0.0, beta = 0.0, gamma = 0.0, delta = 0.0;
};

// How close to a singularity the plant may go before it stops.
struct SingularityGuard {
  double min_cos_beta = 1e-6;
  double min_sin_eps_minus_delta = 1e-6;
  // H* = 2B cos(eps - delta) divides beta' and alpha': rotors anti-parallel, no directivity.
  double min_cos_eps_minus_delta = 1e-6;
  double min_cos_lat = 1e-6;
};

// (1.1) for the two-rotor gyrosphere: delta' = M_z/Xi*, then beta', alpha', gamma'.
GyroRates two_rotor_rates(const GyroParams& gyro, const EarthParams& earth, const GyroAngles& x,
                          double lat, double vn, double ve, const Torques& m,
                          const SingularityGuard& guard = {});

// Section 3: the single-rotor gyroscope (eps = 0, gamma = delta = 0, M_z = M_y1 = 0):
// the first two equations of (1.1) with H* = H = 2B.
GyroRates single_rotor_rates(const GyroParams& gyro, const EarthParams& earth, const GyroAngles& x,
                             double lat, double vn, double ve, const Torques& m,
                             const SingularityGuard& guard = {});

// What the stabilised platform measures: beta, gamma and psi + alpha.
Measurement measure(const GyroAngles& x, double course);

}  // namespace gyrocosim::model
