#include "gyrocosim/tracks/track.hpp"
namespace gyrocosim::tracks {
Track read_gpx(const std::string& path, const TrackOptions&) { throw TrackError(path + ": GPX not implemented yet"); }
}
