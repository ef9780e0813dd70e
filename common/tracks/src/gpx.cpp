// GPX 1.1 tracks, read with tinyxml2 (Debian's libtinyxml2): every <trkpt lat lon><time> of
// every <trk>/<trkseg>, in file order. GPX 1.1 has no velocity: it is derived from the
// neighbours' positions. A point without <time>, with a time not after the previous point's
// (skipped and counted), or with lat/lon out of range is handled as NMEA's fixes are.
#include <tinyxml2.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "track_common.hpp"

namespace gyrocosim::tracks {

namespace {

[[noreturn]] void fail(const std::string& path, const tinyxml2::XMLElement* e, const std::string& what,
                       const std::string& value, const std::string& allowed) {
  throw TrackError(path + ":" + std::to_string(e->GetLineNum()) + ": <" + e->Name() + "> " + what + ": value '" + value +
                   "' is not allowed (" + allowed + ")");
}

double coordinate(const std::string& path, const tinyxml2::XMLElement* pt, const char* name, double limit) {
  const char* text = pt->Attribute(name);
  const std::string value = text ? text : "";
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  const bool latitude = std::string(name) == "lat";
  if (value.empty() || *end != '\0' || !std::isfinite(v) || !(latitude ? std::fabs(v) < limit : std::fabs(v) <= limit)) {
    fail(path, pt, std::string("attribute ") + name, value,
         latitude ? "decimal degrees, |lat| < 90: the model holds there" : "decimal degrees in [-180, 180]");
  }
  return v * kPi / 180.0;
}

// xsd:dateTime as GPX writes it: YYYY-MM-DDThh:mm:ss[.s*](Z|+hh:mm|-hh:mm) -> seconds since 1970.
double utc_seconds(const std::string& path, const tinyxml2::XMLElement* time) {
  const std::string value = time->GetText() ? time->GetText() : "";
  const std::string allowed = "YYYY-MM-DDThh:mm:ss[.sss] with Z or +-hh:mm";
  int y, mo, d, h, mi, n = 0;
  if (std::sscanf(value.c_str(), "%4d-%2d-%2dT%2d:%2d:%n", &y, &mo, &d, &h, &mi, &n) != 5 || n == 0) {
    fail(path, time, "UTC time", value, allowed);
  }
  char* end = nullptr;
  const double s = std::strtod(value.c_str() + n, &end);
  double offset = 0.0;
  const std::string zone = end;
  int zh = 0, zm = 0;
  if (zone == "Z") {
  } else if (zone.size() == 6 && (zone[0] == '+' || zone[0] == '-') && std::sscanf(zone.c_str() + 1, "%2d:%2d", &zh, &zm) == 2) {
    offset = (zone[0] == '+' ? 1 : -1) * (3600.0 * zh + 60.0 * zm);
  } else {
    fail(path, time, "UTC time", value, allowed);
  }
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || !(s >= 0 && s < 61)) fail(path, time, "UTC time", value, allowed);
  return static_cast<double>(days_from_civil(y, mo, d)) * 86400.0 + 3600.0 * h + 60.0 * mi + s - offset;
}

}  // namespace

Track read_gpx(const std::string& path, const TrackOptions& options) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw TrackError(path + ":" + std::to_string(doc.ErrorLineNum()) + ": not a readable XML file (" + doc.ErrorStr() + ")");
  }
  const tinyxml2::XMLElement* gpx = doc.FirstChildElement("gpx");
  if (gpx == nullptr) throw TrackError(path + ": the root element must be <gpx> (GPX 1.1)");
  const char* version = gpx->Attribute("version");
  if (version == nullptr || std::string(version) != "1.1") {
    fail(path, gpx, "attribute version", version ? version : "", "1.1");
  }
  Track track;
  track.path = path;
  track.format = "gpx";
  track.max_gap = options.max_gap;
  std::vector<Fix> fixes;
  for (const auto* wpt = gpx->FirstChildElement("wpt"); wpt; wpt = wpt->NextSiblingElement("wpt")) ++track.skipped.other;
  for (const auto* trk = gpx->FirstChildElement("trk"); trk; trk = trk->NextSiblingElement("trk")) {
    for (const auto* seg = trk->FirstChildElement("trkseg"); seg; seg = seg->NextSiblingElement("trkseg")) {
      for (const auto* pt = seg->FirstChildElement("trkpt"); pt; pt = pt->NextSiblingElement("trkpt")) {
        Fix f;
        f.line = pt->GetLineNum();
        f.lat = coordinate(path, pt, "lat", 90.0);
        f.lon = coordinate(path, pt, "lon", 180.0);
        const auto* time = pt->FirstChildElement("time");
        if (time == nullptr) fail(path, pt, "child <time>", "", "every track point needs its UTC time");
        f.t = utc_seconds(path, time);
        if (!fixes.empty() && !(f.t > fixes.back().t)) {
          ++track.skipped.out_of_order;
          continue;
        }
        fixes.push_back(f);
      }
    }
  }
  if (fixes.size() < 2) {
    throw TrackError(path + ": " + std::to_string(fixes.size()) + " track point(s) with a time: at least 2 are needed");
  }
  track.start_utc_s = fixes.front().t;
  finish_track(track, std::move(fixes), {}, "trkpt");
  return track;
}

}  // namespace gyrocosim::tracks
