// Playing a recorded track onto the run's steps (the interpolation is described in track.hpp).
#include <algorithm>
#include <cmath>

#include "gyrocosim/tracks/leg.hpp"
#include "gyrocosim/tracks/track.hpp"

namespace gyrocosim::tracks {

namespace {

// The last i with times(i) <= t among n >= 2 sorted times, at most n - 2: [i, i + 1] holds t.
template <class Time>
std::size_t interval(std::size_t n, double t, Time time) {
  std::size_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (time(mid) <= t ? lo : hi) = mid;
  }
  return lo;
}

double hermite(double s, double h, double p0, double m0, double p1, double m1) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * h * m1;
}

}  // namespace

model::VehicleState sample_track(const Track& track, double t, const model::EarthParams& earth) {
  const auto& f = track.fixes;
  model::VehicleState s;
  if (f.size() == 1) {
    s = {f[0].lat, f[0].lon, f[0].vn, f[0].ve, 0.0, 0.0};
  } else {
    const std::size_t i = interval(f.size(), t, [&](std::size_t j) { return f[j].t; });
    const Fix& a = f[i];
    const Fix& b = f[i + 1];
    const double h = b.t - a.t;
    const double u = (t - a.t) / h;
    const double R = earth.radius;
    s.lat = hermite(u, h, a.lat, a.vn / R, b.lat, b.vn / R);
    s.lon = hermite(u, h, a.lon, a.ve / (R * std::cos(a.lat)), b.lon, b.ve / (R * std::cos(b.lat)));
    s.vn = (1 - u) * a.vn + u * b.vn;
    s.ve = (1 - u) * a.ve + u * b.ve;
  }
  s.speed = std::hypot(s.vn, s.ve);
  s.course = normalized_course(std::atan2(s.ve, s.vn));
  return s;
}

double sample_log_speed(const Track& track, double t, double gnss_speed) {
  const auto& log = track.log;
  if (log.empty()) return gnss_speed;
  if (t <= log.front().t) return log.front().speed;
  if (t >= log.back().t) return log.back().speed;
  const std::size_t lo = interval(log.size(), t, [&](std::size_t j) { return log[j].t; }), hi = lo + 1;
  const double u = (t - log[lo].t) / (log[hi].t - log[lo].t);
  return (1 - u) * log[lo].speed + u * log[hi].speed;
}

}  // namespace gyrocosim::tracks
