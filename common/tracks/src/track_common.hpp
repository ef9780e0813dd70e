#pragma once
// What the NMEA and GPX readers share: calendar arithmetic and the checks and completion of a
// track once its fixes are read.
#include <string>
#include <vector>

#include "gyrocosim/tracks/track.hpp"

namespace gyrocosim::tracks {

constexpr double kPi = 3.14159265358979323846;

// Days from 1970-01-01 to y-m-d (proleptic Gregorian; H. Hinnant's algorithm).
long days_from_civil(int y, int m, int d);

std::string describe(const Skipped& skipped);

// Times from the first fix, longitudes unwrapped across +-180 deg, missing velocities from the
// neighbours' positions; every gap between fixes, and the speed log's cover of the track,
// checked against max_gap. `what` names a fix in messages ("fix", "trkpt").
void finish_track(Track& track, std::vector<Fix> fixes, std::vector<LogSample> log, const std::string& what);

}  // namespace gyrocosim::tracks
