#pragma once
// A recorded track (an NMEA 0183 log or a GPX 1.1 file): fixes in time order, and how it is
// played onto the run's steps.
//
// Interpolation between two fixes (t0, t1): the velocity (v_N, v_E) linearly; the position
// by cubic Hermite interpolation of latitude and longitude with the fixes' own velocities as
// the end slopes (phi' = v_N / R, lon' = v_E / (R cos phi)), so the position passes through
// every fix and its rate agrees with the recorded velocity there. Speed and course are
// those of the interpolated (v_N, v_E).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "gyrocosim/model/types.hpp"

namespace gyrocosim::tracks {

// A bad track file; the message names the file, line, sentence or element, field, value and
// allowed range (the scenario's reader prefixes the key that named the file).
class TrackError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Fix {
  double t = 0.0;     // [s] since the track's first fix
  double lat = 0.0;   // [rad]
  double lon = 0.0;   // [rad]
  double vn = 0.0;    // [m/s]
  double ve = 0.0;    // [m/s]
  long line = 0;      // where it came from, for messages
  bool has_velocity = false;  // GPX and a GGA without VTG: derived from the neighbours' positions
};

// A speed-log reading (NMEA VHW or VBW: speed through the water), at the time of the fix
// that precedes it in the file.
struct LogSample {
  double t = 0.0;
  double speed = 0.0;  // [m/s]
};

// What was left out, and why (summary.json's configuration shows it).
struct Skipped {
  long invalid = 0;       // NMEA: a line that is not a whole sentence, or whose checksum is wrong or missing
  long void_fix = 0;      // RMC status V, GGA quality 0, VBW/VTG mode N: the receiver had no fix
  long out_of_order = 0;  // a fix whose time is not after the previous one's (duplicates included)
  long other = 0;         // sentences this reader does not use (GSV, GSA, AIS, ...), GPX waypoints
};

struct Track {
  std::string path;
  std::string format;  // "nmea" or "gpx"
  std::vector<Fix> fixes;
  std::vector<LogSample> log;  // empty: the GNSS speed is the speed log's
  Skipped skipped;
  double start_utc_s = 0.0;  // the first fix's UTC, seconds since 1970 (0 when unknown)
  double max_gap = 0.0;      // the limit it was read with [s]
  double duration() const { return fixes.empty() ? 0.0 : fixes.back().t; }
};

struct TrackOptions {
  double max_gap = 10.0;  // [s] the longest allowed time between two consecutive fixes
};

// Each throws TrackError naming the file, the line, the sentence or element, the
// field, its value and the allowed range.
Track read_nmea(const std::string& path, const TrackOptions& options);
Track read_gpx(const std::string& path, const TrackOptions& options);

// The track's motion at t (0 <= t <= duration()), interpolated as above.
model::VehicleState sample_track(const Track& track, double t, const model::EarthParams& earth);
// The speed log at t: linear between readings, held before the first and after the last;
// the GNSS speed where the track has none.
double sample_log_speed(const Track& track, double t, double gnss_speed);

}  // namespace gyrocosim::tracks
