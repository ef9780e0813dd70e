#pragma once
#include "gyrocosim/model/types.hpp"

namespace gyrocosim::model {

// Rotation rate of the geographic frame projected on xi (east), eta (north), zeta (up).
struct FrameRates {
  double u1, u2, u3;
};

// u1 = -v_N/R, u2 = U cos(phi) + v_E/R, u3 = U sin(phi) + (v_E/R) tan(phi).
FrameRates frame_rates(const EarthParams& earth, double lat, double vn, double ve);
// The same from sin, cos and tan of phi, for a caller that has them (the right-hand sides
// need cos(phi) for their guard: one libm call fewer per evaluation).
FrameRates frame_rates(const EarthParams& earth, double sin_lat, double cos_lat, double tan_lat, double vn, double ve);

// Kinematics: phi' = v_N/R, lon' = v_E/(R cos phi).
double lat_rate(const EarthParams& earth, double vn);
double lon_rate(const EarthParams& earth, double lat, double ve);

}  // namespace gyrocosim::model
