// NMEA 0183 logs. What is read, and what a user may expect of each kind of line:
// - $--RMC (time, status, position, SOG, COG, date): the fixes, when the log has any valid one.
//   Otherwise $--GGA (time, position, quality) gives the fixes and the $--VTG that follows a
//   GGA in its epoch gives its velocity (a GGA without one gets the velocity of its
//   neighbours' positions, as GPX does).
// - $--VHW (water speed, knots or km/h) and $--VBW (longitudinal water speed, status): the
//   speed log, timed by the fix that precedes it.
// - Skipped and counted: a line that is not a whole sentence or whose checksum is wrong or
//   missing (a torn or noisy line: the recorder's, not the vehicle's, fault); a fix flagged void
//   (RMC status V or mode N, GGA quality 0, VBW status V); a fix whose time is not after the
//   previous fix's (out of order or repeated); sentences of other kinds. Blank lines and lines
//   starting with '#' (gpsd's logs carry such comments) are ignored.
// - Errors, naming the file, line, sentence, field, value and allowed range: a sentence with a
//   valid checksum whose field is malformed or out of range (the device said it, and it is
//   wrong), a gap between fixes longer than max_gap, a speed log that does not cover the track,
//   fewer than two fixes.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "track_common.hpp"

namespace gyrocosim::tracks {

namespace {

constexpr double kKnot = 1852.0 / 3600.0;  // m/s

struct Sentence {
  std::string type;                 // RMC, GGA, ... (the talker dropped)
  std::string name;                 // as written, e.g. $GPRMC, for messages
  std::vector<std::string> fields;  // fields[0] is the address
  long line = 0;
};

class Reader {
 public:
  Reader(const std::string& path, const Sentence& s) : path_(path), s_(s) {}

  [[noreturn]] void fail(std::size_t i, const std::string& what, const std::string& allowed) const {
    throw TrackError(path_ + ":" + std::to_string(s_.line) + ": " + s_.name + " field " + std::to_string(i) + " (" + what +
                     "): value '" + field(i) + "' is not allowed (" + allowed + ")");
  }
  std::string field(std::size_t i) const { return i < s_.fields.size() ? s_.fields[i] : std::string(); }
  bool empty(std::size_t i) const { return field(i).empty(); }

  double number(std::size_t i, const std::string& what, double lo, double hi, const std::string& allowed) const {
    const std::string f = field(i);
    char* end = nullptr;
    const double v = std::strtod(f.c_str(), &end);
    if (f.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) fail(i, what, allowed);
    return v;
  }
  char letter(std::size_t i, const std::string& what, const std::string& allowed_letters) const {
    const std::string f = field(i);
    if (f.size() != 1 || allowed_letters.find(f[0]) == std::string::npos) {
      std::string allowed = "one of";
      for (char c : allowed_letters) allowed += std::string(" ") + c;
      fail(i, what, allowed);
    }
    return f[0];
  }
  // ddmm.mmm (latitude, degrees <= 90) or dddmm.mmm (longitude, <= 180), then the hemisphere.
  double angle(std::size_t i, bool latitude) const {
    const char* what = latitude ? "latitude" : "longitude";
    const std::string allowed = latitude ? "ddmm.mmm, dd <= 90, mm < 60" : "dddmm.mmm, ddd <= 180, mm < 60";
    const double v = number(i, what, 0.0, latitude ? 9000.0 : 18000.0, allowed);
    const double deg = std::floor(v / 100.0), min = v - 100.0 * deg;
    const std::size_t dot = field(i).find('.');
    const std::size_t int_digits = dot == std::string::npos ? field(i).size() : dot;
    if (min >= 60.0 || int_digits != (latitude ? 4u : 5u)) fail(i, what, allowed);
    const char hemisphere = letter(i + 1, latitude ? "N/S" : "E/W", latitude ? "NS" : "EW");
    const double rad = (deg + min / 60.0) * kPi / 180.0;
    if (latitude && !(rad < kPi / 2)) fail(i, what, "|lat| < 90 deg: the model holds there");
    return (hemisphere == 'S' || hemisphere == 'W') ? -rad : rad;
  }
  // hhmmss[.sss] -> seconds of the day.
  double time_of_day(std::size_t i) const {
    const std::string f = field(i);
    const std::string allowed = "hhmmss[.sss], hh < 24, mm < 60, ss < 61";
    if (f.size() < 6) fail(i, "UTC time", allowed);
    const double v = number(i, "UTC time", 0.0, 240000.0, allowed);
    const double hh = std::floor(v / 10000.0), mm = std::floor((v - 1e4 * hh) / 100.0), ss = v - 1e4 * hh - 100.0 * mm;
    if (hh >= 24 || mm >= 60 || ss >= 61) fail(i, "UTC time", allowed);
    return 3600.0 * hh + 60.0 * mm + ss;
  }
  // ddmmyy -> days since 1970-01-01 (yy < 80: 20yy, as NMEA receivers mean it).
  long date(std::size_t i) const {
    const std::string f = field(i);
    const std::string allowed = "ddmmyy, a real date";
    if (f.size() != 6 || f.find_first_not_of("0123456789") != std::string::npos) fail(i, "date", allowed);
    const int d = std::stoi(f.substr(0, 2)), m = std::stoi(f.substr(2, 2)), yy = std::stoi(f.substr(4, 2));
    const int y = yy < 80 ? 2000 + yy : 1900 + yy;
    static const int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    if (m < 1 || m > 12 || d < 1 || d > kDays[m - 1] || (m == 2 && d == 29 && !leap)) fail(i, "date", allowed);
    return days_from_civil(y, m, d);
  }
  // SOG [knots] and COG [deg true] -> (v_N, v_E); an empty COG only at rest.
  void velocity(std::size_t sog_i, std::size_t cog_i, Fix& fix) const {
    const double sog = number(sog_i, "speed over ground, knots", 0.0, 1e4, "a number in [0, 10000] knots") * kKnot;
    if (empty(cog_i)) {
      if (sog != 0.0) fail(cog_i, "course over ground", "a number in [0, 360] deg; empty only at speed 0");
      fix.vn = fix.ve = 0.0;
    } else {
      const double cog = number(cog_i, "course over ground, deg true", 0.0, 360.0, "a number in [0, 360] deg") * kPi / 180.0;
      fix.vn = sog * std::cos(cog);
      fix.ve = sog * std::sin(cog);
    }
    fix.has_velocity = true;
  }

 private:
  const std::string& path_;
  const Sentence& s_;
};

// "$GPRMC,...*hh" -> the sentence, or false when it is not a whole sentence with a good checksum.
bool parse_sentence(const std::string& line, long line_no, Sentence& s) {
  if (line.size() < 9 || line[0] != '$') return false;
  const std::size_t star = line.rfind('*');
  if (star == std::string::npos || star + 3 != line.size()) return false;
  unsigned sum = 0;
  for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(line[i]);
  unsigned given = 0;
  if (std::sscanf(line.c_str() + star + 1, "%2x", &given) != 1 || given != sum) return false;
  s.fields.clear();
  std::stringstream body(line.substr(1, star - 1));
  std::string f;
  while (std::getline(body, f, ',')) s.fields.push_back(f);
  if (line[star - 1] == ',') s.fields.emplace_back();
  if (s.fields.empty() || s.fields[0].size() != 5) {
    s.type.clear();  // proprietary ($P...) or unknown addresses: not ours
  } else {
    s.type = s.fields[0].substr(2);
  }
  s.name = "$" + (s.fields.empty() ? std::string() : s.fields[0]);
  s.line = line_no;
  return true;
}

}  // namespace

Track read_nmea(const std::string& path, const TrackOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TrackError(path + ": cannot open the NMEA log");
  Track track;
  track.path = path;
  track.format = "nmea";
  track.max_gap = options.max_gap;
  std::vector<Sentence> sentences;
  std::string line;
  bool any_rmc = false;
  for (long line_no = 1; std::getline(in, line); ++line_no) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    Sentence s;
    if (!parse_sentence(line, line_no, s)) {
      ++track.skipped.invalid;
      continue;
    }
    any_rmc = any_rmc || s.type == "RMC";
    sentences.push_back(std::move(s));
  }
  // The fixes in absolute time [s since 1970, or of the first day when only GGA gives time].
  std::vector<Fix> fixes;
  std::vector<LogSample> log;
  bool epoch_has_vtg = false;
  double day_offset = 0.0, last_tod = -1.0;
  for (const Sentence& s : sentences) {
    const Reader r(path, s);
    const std::string& type = s.type;
    if (type == "RMC" || (type == "GGA" && !any_rmc)) {
      Fix fix;
      fix.line = s.line;
      if (type == "RMC") {
        const char status = r.letter(2, "status", "AV");
        const bool void_mode = !r.empty(12) && r.letter(12, "mode", "ADEMSNFRP") == 'N';
        if (status == 'V' || void_mode) {
          ++track.skipped.void_fix;
          continue;
        }
        fix.t = static_cast<double>(r.date(9)) * 86400.0 + r.time_of_day(1);
        fix.lat = r.angle(3, true);
        fix.lon = r.angle(5, false);
        r.velocity(7, 8, fix);
      } else {
        const double quality = r.number(6, "fix quality", 0, 8, "0 (invalid) to 8");
        if (quality == 0) {
          ++track.skipped.void_fix;
          continue;
        }
        const double tod = r.time_of_day(1);
        if (last_tod >= 0 && tod < last_tod - 43200.0) day_offset += 86400.0;  // past midnight
        last_tod = tod;
        fix.t = day_offset + tod;
        fix.lat = r.angle(2, true);
        fix.lon = r.angle(4, false);
      }
      if (!fixes.empty() && !(fix.t > fixes.back().t)) {
        ++track.skipped.out_of_order;
        epoch_has_vtg = true;  // a VTG after a dropped fix is not this epoch's either
        continue;
      }
      fixes.push_back(fix);
      epoch_has_vtg = false;
    } else if (type == "VTG" && !any_rmc) {
      if (!r.empty(9) && r.letter(9, "mode", "ADEMSNFRP") == 'N') {
        ++track.skipped.void_fix;
      } else if (!fixes.empty() && !epoch_has_vtg) {
        r.velocity(5, 1, fixes.back());
        epoch_has_vtg = true;
      } else {
        ++track.skipped.other;
      }
    } else if (type == "VHW" || type == "VBW") {
      double speed = 0.0;
      if (type == "VHW") {
        if (!r.empty(5)) {
          speed = r.number(5, "speed through water, knots", 0.0, 1e4, "a number in [0, 10000] knots") * kKnot;
        } else {
          speed = r.number(7, "speed through water, km/h", 0.0, 2e4, "a number in [0, 20000] km/h") / 3.6;
        }
      } else {
        if (r.letter(3, "water speed status", "AV") == 'V') {
          ++track.skipped.void_fix;
          continue;
        }
        speed = r.number(1, "longitudinal water speed, knots", 0.0, 1e4,
                         "a number in [0, 10000] knots; going astern is not modelled") * kKnot;
      }
      if (fixes.empty()) {
        ++track.skipped.other;  // before the first fix: no time to give it
        continue;
      }
      const double t = fixes.back().t;
      if (!log.empty() && log.back().t == t) {
        log.back().speed = speed;  // the latest reading of an epoch
      } else {
        log.push_back({t, speed});
      }
    } else {
      ++track.skipped.other;
    }
  }
  if (fixes.size() < 2) {
    throw TrackError(path + ": " + std::to_string(fixes.size()) +
                     " valid fix(es) (RMC with status A, or GGA with quality > 0 when the log has no RMC): "
                     "at least 2 are needed; skipped " + describe(track.skipped));
  }
  if (any_rmc) track.start_utc_s = fixes.front().t;
  finish_track(track, std::move(fixes), std::move(log), "fix");
  return track;
}

}  // namespace gyrocosim::tracks
