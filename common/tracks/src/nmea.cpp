#include "gyrocosim/tracks/track.hpp"
namespace gyrocosim::tracks {
Track read_nmea(const std::string& path, const TrackOptions&) { throw TrackError(path + ": NMEA not implemented yet"); }
}
