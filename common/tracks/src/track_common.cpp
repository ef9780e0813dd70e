#include "track_common.hpp"

#include <cmath>
#include <cstdio>

namespace gyrocosim::tracks {

namespace {
// Velocities derived from positions use the default Earth radius (the scenario's is not known here).
constexpr double kRadius = 6.371e6;

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g s", s);
  return buf;
}
}  // namespace

long days_from_civil(int y, int m, int d) {
  y -= m <= 2 ? 1 : 0;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153L * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

std::string describe(const Skipped& s) {
  return std::to_string(s.invalid) + " invalid line(s), " + std::to_string(s.void_fix) + " void fix(es), " +
         std::to_string(s.out_of_order) + " out of order, " + std::to_string(s.other) + " other";
}

void finish_track(Track& track, std::vector<Fix> fixes, std::vector<LogSample> log, const std::string& what) {
  const double t0 = fixes.front().t;
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    Fix& f = fixes[i];
    if (i > 0) {
      const Fix& p = fixes[i - 1];
      const double gap = f.t - p.t;
      if (gap > track.max_gap) {
        throw TrackError(track.path + ":" + std::to_string(f.line) + ": " + what + " at " + seconds(f.t - t0) +
                         " from the start comes " + seconds(gap) + " after the previous one (line " +
                         std::to_string(p.line) + "): a gap longer than vehicle.max_gap = " + seconds(track.max_gap) +
                         " (allowed: at most max_gap; raise it or cut the track)");
      }
      f.lon += 2 * kPi * std::round((p.lon - f.lon) / (2 * kPi));  // across the date line
    }
  }
  for (Fix& f : fixes) f.t -= t0;
  // A velocity from the neighbours' positions: central where there are two, else one-sided.
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    if (fixes[i].has_velocity) continue;
    const Fix& a = fixes[i > 0 ? i - 1 : i];
    const Fix& b = fixes[i + 1 < fixes.size() ? i + 1 : i];
    const double dt = b.t - a.t;
    fixes[i].vn = kRadius * (b.lat - a.lat) / dt;
    fixes[i].ve = kRadius * std::cos(fixes[i].lat) * (b.lon - a.lon) / dt;
  }
  for (LogSample& l : log) l.t -= t0;
  if (!log.empty()) {
    const double end = fixes.back().t;
    double prev = 0.0;
    for (const LogSample& l : log) {
      if (l.t - prev > track.max_gap) {
        throw TrackError(track.path + ": the speed log (VHW/VBW) has no reading for " + seconds(l.t - prev) + " from " +
                         seconds(prev) + " after the track's start (allowed: at most vehicle.max_gap = " +
                         seconds(track.max_gap) + ")");
      }
      prev = l.t;
    }
    if (end - prev > track.max_gap) {
      throw TrackError(track.path + ": the speed log (VHW/VBW) ends " + seconds(end - prev) +
                       " before the track (allowed: at most vehicle.max_gap = " + seconds(track.max_gap) + ")");
    }
  }
  track.fixes = std::move(fixes);
  track.log = std::move(log);
}

}  // namespace gyrocosim::tracks
