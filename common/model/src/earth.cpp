#include "gyrocosim/model/earth.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gyrocosim::model {

FrameRates frame_rates(const EarthParams& earth, double lat, double vn, double ve) {
  return frame_rates(earth, std::sin(lat), std::cos(lat), std::tan(lat), vn, ve);
}

FrameRates frame_rates(const EarthParams& earth, double sin_lat, double cos_lat, double tan_lat, double vn, double ve) {
  const double u = earth.rotation_rate;
  const double r = earth.radius;
  return FrameRates{-vn / r, u * cos_lat + ve / r, u * sin_lat + (ve / r) * tan_lat};
}

double lat_rate(const EarthParams& earth, double vn) { return vn / earth.radius; }

double lon_rate(const EarthParams& earth, double lat, double ve) {
  const double cos_lat = std::cos(lat);
  // At the pole the longitude is undefined: refuse rather than return inf.
  if (!(cos_lat > 0.0)) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "lon_rate: latitude " << lat << " rad is at or beyond a pole (cos(lat) = " << cos_lat
        << "); the model holds for |lat| < 90 deg";
    throw std::domain_error(msg.str());
  }
  return ve / (earth.radius * cos_lat);
}

}  // namespace gyrocosim::model
