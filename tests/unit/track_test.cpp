// Recorded tracks: the NMEA 0183 reader on sentences of a third party (go-nmea's test vectors,
// Debian's golang-github-adrianmo-go-nmea-dev), on logs written here (good and broken), the
// GPX 1.1 reader, the interpolation onto the run's steps, and the scenario keys.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/tracks/track.hpp"
#include "gyrocosim/trajectory/trajectory.hpp"

namespace fs = std::filesystem;
namespace tracks = gyrocosim::tracks;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kKnot = 1852.0 / 3600.0;
constexpr double kR = 6.371e6;

// "$" + body + "*" + the XOR checksum.
std::string sentence(const std::string& body) {
  unsigned sum = 0;
  for (char c : body) sum ^= static_cast<unsigned char>(c);
  char buf[8];
  std::snprintf(buf, sizeof buf, "*%02X", sum);
  return "$" + body + buf;
}

std::string ddmm(double deg, bool lat) {
  const double a = std::fabs(deg);
  char buf[32];
  std::snprintf(buf, sizeof buf, lat ? "%02d%07.4f,%c" : "%03d%07.4f,%c", static_cast<int>(a), (a - std::floor(a)) * 60,
                lat ? (deg < 0 ? 'S' : 'N') : (deg < 0 ? 'W' : 'E'));
  return buf;
}

std::string hhmmss(int s) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%02d%02d%02d.00", s / 3600 % 24, s / 60 % 60, s % 60);
  return buf;
}

// A ship at 12 kn on 045 deg from 43 N 5 E, an RMC and a VHW (log: 11.5 kn) every second.
struct Voyage {
  double lat0 = 43.0, lon0 = 5.0, knots = 12.0, course = 45.0;
  double lat(double t) const { return lat0 + knots * kKnot * std::cos(course * kDeg) * t / kR / kDeg; }
  double lon(double t) const {
    return lon0 + knots * kKnot * std::sin(course * kDeg) * t / (kR * std::cos(0.5 * (lat(t) + lat0) * kDeg)) / kDeg;
  }
  std::string rmc(int t, char status = 'A') const {
    char sog[64];
    std::snprintf(sog, sizeof sog, ",%.1f,%.1f,160326,,,%c", knots, course, status == 'A' ? 'A' : 'N');
    return sentence("GPRMC," + hhmmss(36000 + t) + "," + status + "," + ddmm(lat(t), true) + "," + ddmm(lon(t), false) + sog);
  }
  std::vector<std::string> lines(int seconds) const {
    std::vector<std::string> out;
    for (int t = 0; t <= seconds; ++t) {
      out.push_back(rmc(t));
      out.push_back(sentence("VWVHW,45.0,T,43.0,M,11.5,N,21.3,K"));
      out.push_back(sentence("GPGSV,3,1,11,03,03,111,00,04,15,270,00,06,01,010,00,13,06,292,00"));
    }
    return out;
  }
};

class TrackFiles : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("gyrocosim-track-" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::vector<std::string>& lines) {
    std::ofstream out(dir / name, std::ios::binary);
    for (const auto& l : lines) out << l << "\r\n";
    return (dir / name).string();
  }
  void expect_error(const std::string& path, const std::vector<std::string>& parts, double max_gap = 10.0) {
    try {
      tracks::read_nmea(path, {max_gap});
      FAIL() << "accepted " << path;
    } catch (const tracks::TrackError& e) {
      for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << "\nlacks: " << p;
    }
  }
};

}  // namespace

// go-nmea's RMC example (the NMEA 0183 standard's own): 51 deg 33.82' N, 0 deg 42.24' W,
// 173.8 kn on 231.8 deg true, 1994-06-13 22:05:16 UTC; its checksum *70 is theirs.
TEST_F(TrackFiles, ThirdPartySentencesReadAsTheStandardSays) {
  const auto path = write("third.nmea", {"$GPRMC,220516,A,5133.82,N,00042.24,W,173.8,231.8,130694,004.2,W*70",
                                         sentence("GPRMC,220517,A,5133.80,N,00042.27,W,173.8,231.8,130694,004.2,W"),
                                         "$VWVHW,45.0,T,43.0,M,3.5,N,6.4,K*56"});
  const auto t = tracks::read_nmea(path, {});
  ASSERT_EQ(t.fixes.size(), 2u);
  EXPECT_EQ(t.start_utc_s, 771545116.0);
  EXPECT_NEAR(t.fixes[0].lat, (51 + 33.82 / 60) * kDeg, 1e-15);
  EXPECT_NEAR(t.fixes[0].lon, -(42.24 / 60) * kDeg, 1e-15);  // W is negative
  EXPECT_NEAR(t.fixes[0].vn, 173.8 * kKnot * std::cos(231.8 * kDeg), 1e-12);
  EXPECT_LT(t.fixes[0].vn, 0);  // 231.8 deg: south-west
  EXPECT_LT(t.fixes[0].ve, 0);
  EXPECT_EQ(t.fixes[1].t, 1.0);
  ASSERT_EQ(t.log.size(), 1u);
  EXPECT_NEAR(t.log[0].speed, 3.5 * kKnot, 1e-15);
  EXPECT_EQ(t.log[0].t, 1.0);  // timed by the fix before it
  // A changed character fails the checksum: skipped and counted.
  const auto bad = write("bad.nmea", {"$GPRMC,220516,A,5133.82,N,00042.24,W,173.8,231.8,130694,004.2,W*71",
                                      "$GPRMC,220516,A,5133.82,N,00042.24,W,173.8,231.8,130694,004.2,W*70",
                                      sentence("GPRMC,220517,A,5133.80,N,00042.27,W,173.8,231.8,130694,004.2,W")});
  EXPECT_EQ(tracks::read_nmea(bad, {}).skipped.invalid, 1);
}

TEST_F(TrackFiles, VoyageIsInterpolatedOntoTheSteps) {
  const Voyage v;
  const auto t = tracks::read_nmea(write("v.nmea", v.lines(120)), {});
  ASSERT_EQ(t.fixes.size(), 121u);
  EXPECT_EQ(t.skipped.other, 121);  // the GSVs
  EXPECT_EQ(t.duration(), 120.0);
  const gyrocosim::model::EarthParams earth;
  for (const double time : {0.0, 0.3, 47.5, 119.9, 120.0}) {
    const auto s = tracks::sample_track(t, time, earth);
    // NMEA gives 1e-4 minutes (0.19 m): the interpolated position is the voyage's within that.
    EXPECT_NEAR(s.lat, v.lat(time) * kDeg, 0.2 / kR) << time;
    EXPECT_NEAR(s.lon, v.lon(time) * kDeg, 0.2 / (kR * std::cos(s.lat))) << time;
    EXPECT_NEAR(s.speed, 12 * kKnot, 1e-12);
    EXPECT_NEAR(s.course, 45 * kDeg, 1e-12);
    EXPECT_NEAR(tracks::sample_log_speed(t, time, s.speed), 11.5 * kKnot, 1e-12);
  }
  // Hermite: the position passes through the fixes, its slope is the recorded velocity.
  const auto a = tracks::sample_track(t, 10.0, earth), b = tracks::sample_track(t, 10.001, earth);
  EXPECT_EQ(a.lat, t.fixes[10].lat);
  EXPECT_NEAR((b.lat - a.lat) / 0.001, t.fixes[10].vn / kR, 1e-3 * t.fixes[10].vn / kR);
}

TEST_F(TrackFiles, BrokenSentencesAreSkippedAndCounted) {
  const Voyage v;
  std::vector<std::string> lines = v.lines(30);
  lines.insert(lines.begin() + 3, "# a comment, as in gpsd's logs");
  lines.insert(lines.begin() + 4, "");
  lines.insert(lines.begin() + 5, v.rmc(1).substr(0, 30));             // torn line
  lines.insert(lines.begin() + 6, v.rmc(1).substr(0, v.rmc(1).size() - 1) + "0");  // wrong checksum
  lines.insert(lines.begin() + 7, "GPRMC,no dollar*00");
  lines.push_back(v.rmc(31, 'V'));  // void: the receiver lost its fix
  lines.push_back(v.rmc(29));        // back in time
  lines.push_back(v.rmc(30));        // repeated
  const auto t = tracks::read_nmea(write("b.nmea", lines), {});
  EXPECT_EQ(t.fixes.size(), 31u);
  EXPECT_EQ(t.skipped.invalid, 3);
  EXPECT_EQ(t.skipped.void_fix, 1);
  EXPECT_EQ(t.skipped.out_of_order, 2);
}

TEST_F(TrackFiles, BadValuesAndGapsAreErrorsNamingTheLine) {
  const Voyage v;
  auto with = [&](int at, const std::string& line) {
    auto lines = v.lines(20);
    lines[static_cast<std::size_t>(at)] = line;
    return lines;
  };
  expect_error(write("lat.nmea", with(3, sentence("GPRMC,100001.00,A,9512.0000,N,00500.0000,E,12.0,45.0,160326,,,A"))),
               {"lat.nmea:4", "$GPRMC field 3 (latitude)", "'9512.0000'", "dd <= 90"});
  expect_error(write("time.nmea", with(3, sentence("GPRMC,106101.00,A,4300.0000,N,00500.0000,E,12.0,45.0,160326,,,A"))),
               {"time.nmea:4", "field 1 (UTC time)", "'106101.00'", "mm < 60"});
  expect_error(write("date.nmea", with(3, sentence("GPRMC,100001.00,A,4300.0000,N,00500.0000,E,12.0,45.0,300226,,,A"))),
               {"date.nmea:4", "field 9 (date)", "'300226'"});
  expect_error(write("cog.nmea", with(3, sentence("GPRMC,100001.00,A,4300.0000,N,00500.0000,E,12.0,,160326,,,A"))),
               {"cog.nmea:4", "field 8 (course over ground)", "empty only at speed 0"});
  expect_error(write("ns.nmea", with(3, sentence("GPRMC,100001.00,A,4300.0000,X,00500.0000,E,12.0,45.0,160326,,,A"))),
               {"ns.nmea:4", "field 4 (N/S)", "one of N S"});
  expect_error(write("nan.nmea", with(3, sentence("GPRMC,100001.00,A,4300.0000,N,00500.0000,E,nan,45.0,160326,,,A"))),
               {"nan.nmea:4", "field 7 (speed over ground, knots)", "'nan'", "[0, 10000] knots"});
  expect_error(write("inf.nmea", with(3, sentence("GPRMC,100001.00,A,inf,N,00500.0000,E,12.0,45.0,160326,,,A"))),
               {"inf.nmea:4", "field 3 (latitude)", "'inf'"});
  expect_error(write("vhw.nmea", with(4, sentence("VWVHW,45.0,T,43.0,M,-3,N,,K"))),
               {"vhw.nmea:5", "$VWVHW field 5 (speed through water, knots)", "'-3'"});
  // A gap of 13 s (the fixes of 5..16 s lost) against the default limit of 10 s; allowed at 15 s.
  auto gap = v.lines(40);
  gap.erase(gap.begin() + 15, gap.begin() + 51);
  const auto gap_path = write("gap.nmea", gap);
  expect_error(gap_path, {"gap.nmea:16", "at 17 s", "13 s after the previous one (line 13)", "vehicle.max_gap = 10 s"});
  EXPECT_EQ(tracks::read_nmea(gap_path, {15.0}).fixes.size(), 29u);
  // The speed log must cover the track as the fixes do.
  auto log_gap = v.lines(40);
  for (std::size_t i = 1; i < 3 * 20; i += 3) log_gap[i] = sentence("GPGSA,A,3,,,,,,,,,,,,,1.0,1.0,1.0");
  expect_error(write("log.nmea", log_gap), {"log.nmea", "speed log (VHW/VBW) has no reading for 20 s"});
  expect_error(write("one.nmea", {v.rmc(0), v.rmc(1, 'V')}), {"one.nmea", "1 valid fix(es)", "1 void fix(es)"});
  expect_error((dir / "missing.nmea").string(), {"missing.nmea: cannot open"});
}

// Without RMC, GGA gives the fixes and the VTG of each epoch their velocity; midnight passes.
TEST_F(TrackFiles, GgaWithVtg) {
  std::vector<std::string> lines;
  for (int t = 0; t < 6; ++t) {
    lines.push_back(sentence("GPGGA," + hhmmss(86397 + t) + ",4300.0000,N,00500.0000,E,1,08,0.9,10.0,M,47.0,M,,"));
    if (t != 2) lines.push_back(sentence("GPVTG,90.0,T,88.0,M,0.0,N,0.0,K,A"));
  }
  lines[0] = sentence("GPGGA,235957.00,4300.0000,N,00500.0000,E,0,00,,,M,,M,,");  // no fix yet
  const auto t = tracks::read_nmea(write("gga.nmea", lines), {});
  ASSERT_EQ(t.fixes.size(), 5u);
  EXPECT_EQ(t.skipped.void_fix, 1);
  EXPECT_EQ(t.duration(), 4.0);  // 23:59:58 .. 00:00:02
  EXPECT_EQ(t.start_utc_s, 0.0);  // GGA has no date
  EXPECT_EQ(t.fixes[1].vn, 0.0);  // the epoch without VTG: from its neighbours' (equal) positions
}

TEST_F(TrackFiles, Gpx11) {
  std::ofstream out(dir / "t.gpx");
  out << "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\" creator=\"test\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n"
         "<wpt lat=\"1\" lon=\"1\"/>\n<trk><trkseg>\n";
  for (int i = 0; i <= 10; ++i) {
    out << "<trkpt lat=\"" << 10.0 + i * 1e-4 << "\" lon=\"179.9995\"><time>2026-03-16T10:00:" << (i < 10 ? "0" : "") << i
        << "Z</time></trkpt>\n";
  }
  out << "<trkpt lat=\"10.001\" lon=\"-179.9999\"><time>2026-03-16T11:00:11+01:00</time></trkpt>\n";
  out << "</trkseg></trk></gpx>\n";
  out.close();
  const auto t = tracks::read_gpx((dir / "t.gpx").string(), {});
  ASSERT_EQ(t.fixes.size(), 12u);
  EXPECT_EQ(t.skipped.other, 1);
  EXPECT_EQ(t.duration(), 11.0);
  EXPECT_NEAR(t.fixes[5].vn, kR * 1e-4 * kDeg, 1e-9);  // from the positions, 11.1 m/s north
  EXPECT_NEAR(t.fixes[11].lon, (180.0001) * kDeg, 1e-12);  // across the date line, unwrapped
  std::ofstream bad(dir / "bad.gpx");
  bad << "<gpx version=\"1.1\"><trk><trkseg>\n<trkpt lat=\"91\" lon=\"0\"><time>2026-03-16T10:00:00Z</time></trkpt>\n"
         "</trkseg></trk></gpx>\n";
  bad.close();
  try {
    tracks::read_gpx((dir / "bad.gpx").string(), {});
    FAIL();
  } catch (const tracks::TrackError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.gpx:2: <trkpt> attribute lat: value '91'"), std::string::npos) << e.what();
  }
}

TEST_F(TrackFiles, ScenarioPlaysTheTrack) {
  const Voyage v;
  write("v.nmea", v.lines(60));
  const std::string head = "name: n\ngyrosphere: {model: two_rotor, B: 0.70710678, epsilon_deg: 45, kappa: 0.0016}\n"
                           "correction: {K: 3.6}\n";
  const std::string scenario_path = (dir / "n.yaml").string();
  const auto sc = gyrocosim::config::parse_scenario(head + "vehicle: {nmea: v.nmea}\ncosim: {dt: 0.25, duration: auto}\n",
                                                    scenario_path);
  EXPECT_EQ(sc.cosim.steps, 240);
  EXPECT_EQ(sc.cosim.duration, 60.0);
  const gyrocosim::trajectory::Trajectory tr(sc);
  EXPECT_NEAR(tr.at(240).lat, v.lat(60) * kDeg, 0.2 / kR);
  EXPECT_NEAR(tr.instruments(100, tr.at(100), {}).speed, 11.5 * kKnot, 1e-12);  // the speed log, not the GNSS
  const auto json = gyrocosim::config::resolved_json(sc);
  EXPECT_NE(json.find("\"fixes\": 61"), std::string::npos) << json;
  EXPECT_NE(json.find("\"skipped\": {\"invalid\": 0, \"void_fix\": 0, \"out_of_order\": 0, \"other\": 61}"), std::string::npos);
  auto expect = [&](const std::string& text, const std::vector<std::string>& parts) {
    try {
      gyrocosim::config::parse_scenario(head + text, scenario_path);
      FAIL() << text;
    } catch (const gyrocosim::config::ConfigError& e) {
      for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << "\nlacks: " << p;
    }
  };
  expect("vehicle: {nmea: v.nmea}\ncosim: {dt: 0.25, duration: 61}\n", {"vehicle.nmea", "lasts 60 s", "61 s"});
  expect("vehicle: {start: {lat_deg: 1}, legs: [{duration: 1, speed: 1, course_deg: 0}]}\ncosim: {dt: 0.25, duration: auto}\n",
         {"n.yaml:5", "cosim.duration", "auto needs a recorded track"});
  expect("vehicle: {nmea: v.nmea, start: {lat_deg: 1}}\ncosim: {dt: 0.25, duration: auto}\n", {"vehicle.nmea", "excludes"});
  expect("vehicle: {nmea: v.nmea, max_gap: 0}\ncosim: {dt: 0.25, duration: auto}\n", {"vehicle.max_gap", "(0, 3600]"});
  expect("vehicle: {nmea: nothere.nmea}\ncosim: {dt: 0.25, duration: auto}\n", {"n.yaml:4", "vehicle.nmea", "nothere.nmea: cannot open"});
  // Two fixes either side of the pole's neighbourhood whose velocities carry the Hermite path past 90 deg.
  write("pole.nmea", {sentence("GPRMC,100000.00,A,8959.9000,N,00000.0000,E,5000.0,0.0,160326,,,A"),
                      sentence("GPRMC,100001.00,A,8959.9000,N,00000.0000,E,5000.0,180.0,160326,,,A")});
  expect("vehicle: {nmea: pole.nmea}\ncosim: {dt: 0.1, duration: auto}\n",
         {"vehicle.nmea", "the track interpolated at t = ", "reaches latitude 90", "(allowed |lat| < 90 deg)"});
}
