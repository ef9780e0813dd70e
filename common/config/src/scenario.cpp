#include "gyrocosim/config/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/model/time.hpp"
#include "gyrocosim/tracks/leg.hpp"
#include "yaml_reader.hpp"

namespace gyrocosim::config {

namespace {

using detail::MapReader;
// cosim.steps while cosim.duration is `auto` and the track is not read yet.
constexpr std::int64_t kAutoSteps = -1;
using detail::Range;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// Seconds to integer nanoseconds; the value must be representable (1 ns resolution).
std::int64_t to_ns(const MapReader& r, const std::string& key, double seconds) {
  const double ns = seconds * 1e9;
  if (ns > 9.2e18) r.fail(key, "value " + fmt(seconds) + " s is too large");
  const auto whole = static_cast<std::int64_t>(std::llround(ns));
  if (std::fabs(ns - static_cast<double>(whole)) > 1e-3 * std::max(1.0, 1e-9 * std::fabs(ns))) {
    r.fail(key, "value " + fmt(seconds) + " s is not a whole number of nanoseconds");
  }
  return whole;
}

void parse_earth(const MapReader& r, model::EarthParams& earth) {
  earth.rotation_rate = r.number_or("rotation_rate", earth.rotation_rate, detail::positive());
  earth.radius = r.number_or("radius", earth.radius, detail::positive());
  r.reject_unknown_keys();
}

void parse_gyrosphere(const MapReader& r, GyrosphereConfig& g) {
  const std::string model = r.text("model", {"two_rotor", "single_rotor"});
  g.model = model == "two_rotor" ? GyroModel::two_rotor : GyroModel::single_rotor;
  g.params.B = r.number("B", detail::positive());
  if (g.model == GyroModel::two_rotor) {
    g.params.epsilon = r.number("epsilon_deg", detail::open(0.0, 90.0)) * kDeg;
    g.params.kappa = r.number("kappa", detail::positive());
  } else {
    // Section 3: the single-rotor gyroscope has eps = 0 and no antiparallelogram spring.
    g.params.epsilon = r.number_or("epsilon_deg", 0.0, Range{0.0, 0.0, false, false}) * kDeg;
    g.params.kappa = r.number_or("kappa", 0.0, detail::non_negative());
  }
  if (r.has("initial")) {
    const MapReader init = r.map("initial");
    g.initial.alpha = init.number_or("alpha_deg", 0.0, detail::open(-180.0, 180.0)) * kDeg;
    g.initial.beta = init.number_or("beta_deg", 0.0, detail::open(-90.0, 90.0)) * kDeg;
    if (g.model == GyroModel::two_rotor) {
      g.initial.gamma = init.number_or("gamma_deg", 0.0, detail::open(-180.0, 180.0)) * kDeg;
      const double eps_deg = g.params.epsilon / kDeg;
      // eps - delta must stay in (0, 90) deg, or (1.1) cannot be solved for the rates.
      g.initial.delta = init.number_or("delta_deg", 0.0, detail::open(eps_deg - 90.0, eps_deg)) * kDeg;
    } else {
      const Range zero{0.0, 0.0, false, false};
      g.initial.gamma = init.number_or("gamma_deg", 0.0, zero) * kDeg;
      g.initial.delta = init.number_or("delta_deg", 0.0, zero) * kDeg;
    }
    init.reject_unknown_keys();
  } else {
    r.node("initial");
  }
  if (r.has("solver")) {
    const MapReader s = r.map("solver");
    g.solver.rtol = s.number_or("rtol", g.solver.rtol, Range{1e-15, 1e-2, false, false});
    g.solver.atol = s.number_or("atol", g.solver.atol, Range{0.0, 1e-2, true, false});
    g.solver.max_steps = s.integer_or("max_steps", g.solver.max_steps, Range{1.0, 1e9, false, false});
    g.solver.initial_step = s.number_or("initial_step", g.solver.initial_step, Range{0.0, 1.0, false, false});
    s.reject_unknown_keys();
  }
  r.reject_unknown_keys();
}

void parse_correction(const MapReader& r, CorrectionConfig& c) {
  c.law = r.text_or("law", c.law);
  c.gains.K = r.number("K", detail::positive());
  c.gains.mu = r.number_or("mu", c.gains.mu, detail::non_negative());
  c.gains.sigma = r.number_or("sigma", c.gains.sigma, detail::non_negative());
  if (c.law == "plugin") c.plugin_path = r.text("path");
  if (r.has("params")) {
    const MapReader p = r.map("params");
    for (const auto& kv : r.node("params")) {
      const std::string key = kv.first.as<std::string>();
      c.params[key] = p.number(key, detail::any());
    }
  }
  r.reject_unknown_keys();
}

void parse_stability(const MapReader& r, StabilityConfig& s) {
  s.s = r.number("s", detail::positive());
  s.phi_max = r.number("phi_max_deg", Range{0.0, 90.0, false, true}) * kDeg;
  s.vn_max = r.number("vn_max", detail::non_negative());
  s.ve_max = r.number("ve_max", detail::non_negative());
  r.reject_unknown_keys();
}

void parse_vehicle(const MapReader& r, VehicleConfig& v, const std::string& source_dir) {
  const auto relative = [&](std::string path) { return !path.empty() && path[0] != '/' ? source_dir + path : path; };
  const char* const sources[] = {"replay", "nmea", "gpx"};
  int given = 0;
  for (const char* key : sources) given += r.has(key) ? 1 : 0;
  if (given > 1) r.fail("replay", "replay, nmea and gpx exclude each other (give one)");
  if (r.has("replay")) {
    v.replay_path = relative(r.text("replay"));
    if (r.has("legs") || r.has("start")) r.fail("replay", "replay excludes 'start' and 'legs'");
  } else if (r.has("nmea") || r.has("gpx")) {
    const std::string key = r.has("nmea") ? "nmea" : "gpx";
    if (r.has("legs") || r.has("start")) r.fail(key, key + " excludes 'start' and 'legs' (the track gives both)");
    tracks::TrackOptions options;
    // 10 s: ten missed fixes of a 1 Hz receiver; a longer gap is a hole, not noise.
    options.max_gap = r.number_or("max_gap", options.max_gap, Range{0.0, 3600.0, true, false});
    const std::string path = relative(r.text(key));
    try {
      v.track = std::make_shared<const tracks::Track>(key == "nmea" ? tracks::read_nmea(path, options)
                                                                    : tracks::read_gpx(path, options));
    } catch (const tracks::TrackError& e) {
      r.fail(key, e.what());
    }
  } else {
    const MapReader start = r.map("start");
    v.start_lat = start.number("lat_deg", detail::open(-90.0, 90.0)) * kDeg;
    v.start_lon = start.number_or("lon_deg", 0.0, Range{-360.0, 360.0, false, false}) * kDeg;
    start.reject_unknown_keys();
    const YAML::Node legs = r.node("legs");
    if (!legs.IsDefined() || !legs.IsSequence() || legs.size() == 0) {
      r.fail("legs", "must be a non-empty list of {duration, speed, course_deg[, turn_rate_deg_s, acceleration]}");
    }
  }
  if (r.has("instruments")) {
    const MapReader ins = r.map("instruments");
    v.instruments.speed_bias = ins.number_or("speed_bias", 0.0, detail::any());
    v.instruments.speed_scale = ins.number_or("speed_scale", 0.0, Range{-1.0, 1.0, true, true});
    v.instruments.lat_bias = ins.number_or("lat_bias_deg", 0.0, Range{-10.0, 10.0, false, false}) * kDeg;
    ins.reject_unknown_keys();
  }
  r.reject_unknown_keys();
}

// A leg after the first may omit speed and course: it starts as the previous leg ended.
void parse_legs(const MapReader& r, const std::string* source, VehicleConfig& v) {
  const YAML::Node legs = r.node("legs");
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const MapReader leg(legs[i], r.key_path("legs") + "[" + std::to_string(i) + "]", source);
    Leg l;
    l.duration = leg.number("duration", detail::positive());
    const Range speed = detail::non_negative(), course = Range{-360.0, 360.0, false, false};
    if (i == 0 || leg.has("speed")) {
      l.speed = leg.number("speed", speed);
    } else {
      const Leg& p = v.legs.back();
      // Within rounding of 0 counts as 0: the previous leg was checked to end at v >= 0.
      l.speed = std::max(0.0, p.speed + p.acceleration * p.duration);
    }
    if (i == 0 || leg.has("course_deg")) {
      l.course = leg.number("course_deg", course) * kDeg;
    } else {
      const Leg& p = v.legs.back();
      l.course = tracks::normalized_course(p.course + p.turn_rate * p.duration);
    }
    // 90 deg/s and 100 m/s^2 (10 g) bound what any vehicle here does; the quadrature's cost
    // grows with the turn.
    l.turn_rate = leg.number_or("turn_rate_deg_s", 0.0, Range{-90.0, 90.0, false, false}) * kDeg;
    l.acceleration = leg.number_or("acceleration", 0.0, Range{-100.0, 100.0, false, false});
    const double end_speed = l.speed + l.acceleration * l.duration;
    if (end_speed < -1e-9 * std::max(1.0, l.speed)) {
      leg.fail("acceleration", "value " + fmt(l.acceleration) + " m/s^2 takes the speed from " + fmt(l.speed) +
                                   " to " + fmt(end_speed) + " m/s by the leg's end (allowed: speed >= 0 over the whole leg)");
    }
    leg.reject_unknown_keys();
    v.legs.push_back(l);
  }
}

void parse_cosim(const MapReader& r, CosimConfig& c) {
  c.dt = r.number("dt", detail::positive());
  c.dt_ns = to_ns(r, "dt", c.dt);
  if (c.dt_ns <= 0) r.fail("dt", "value " + fmt(c.dt) + " s is below 1 ns");
  const YAML::Node duration = r.node("duration");
  if (duration.IsScalar() && duration.Scalar() == "auto") {
    c.steps = kAutoSteps;  // the recorded track's length, once the vehicle is read
  } else {
    c.duration = r.number("duration", detail::positive());
    const std::int64_t duration_ns = to_ns(r, "duration", c.duration);
    if (duration_ns % c.dt_ns != 0) {
      r.fail("duration", "value " + fmt(c.duration) + " s is not a whole number of steps of dt = " + fmt(c.dt) + " s");
    }
    c.steps = duration_ns / c.dt_ns;
  }
  if (r.has("pace")) {
    const YAML::Node pace = r.node("pace");
    double factor = 0.0;
    if (pace.IsScalar() && pace.Scalar() == "fast") {
      c.pace = {PaceKind::fast, 0.0};
    } else if (pace.IsScalar() && pace.Scalar() == "realtime") {
      c.pace = {PaceKind::realtime, 1.0};
    } else if (pace.IsScalar() && YAML::convert<double>::decode(pace, factor) && std::isfinite(factor) &&
               factor > 0.0) {
      c.pace = {PaceKind::factor, factor};
    } else {
      r.fail("pace", "value " + detail::scalar_text(pace) +
                         " is not allowed (fast, realtime, or a positive real-time factor)");
    }
  }
  c.peer_timeout = r.number_or("peer_timeout", c.peer_timeout, detail::positive());
  c.liveliness_timeout = r.number_or("liveliness_timeout", c.liveliness_timeout, detail::positive());
  r.reject_unknown_keys();
}

void parse_output(const MapReader& r, OutputConfig& o) {
  const YAML::Node formats = r.node("formats");
  const char* const allowed = "a non-empty list of csv, hdf5, each at most once";
  if (!formats.IsDefined() || !formats.IsSequence() || formats.size() == 0) {
    r.fail("formats", "value " + (formats.IsDefined() ? detail::scalar_text(formats) : std::string("missing")) +
                          " is not allowed (" + allowed + ")");
  }
  o = {false, false};
  for (std::size_t i = 0; i < formats.size(); ++i) {
    const YAML::Node f = formats[i];
    const std::string v = detail::scalar_text(f);
    bool* chosen = !f.IsScalar() ? nullptr : v == "csv" ? &o.csv : v == "hdf5" ? &o.hdf5 : nullptr;
    const std::string key = r.key_path("formats") + "[" + std::to_string(i) + "]";
    if (chosen == nullptr) r.fail_at(f, key, "unknown value '" + v + "' (" + allowed + ")");
    if (*chosen) r.fail_at(f, key, "value '" + v + "' given twice (" + allowed + ")");
    *chosen = true;
  }
  r.reject_unknown_keys();
}

// Checks that need several sections: legs cover the run, start on step boundaries, and
// never take the latitude to +-90 deg (anywhere inside a leg, not only at its ends); a track
// covers the run.
void check_vehicle_against_cosim(const MapReader& vehicle, const MapReader& cosim, Scenario& s) {
  if (s.vehicle.track) {
    const double length = s.vehicle.track->duration();
    if (s.cosim.steps == kAutoSteps) {
      s.cosim.steps = static_cast<std::int64_t>(std::floor(length * 1e9 / static_cast<double>(s.cosim.dt_ns)));
      if (s.cosim.steps < 1) {
        vehicle.fail(s.vehicle.track->format, "the track lasts " + fmt(length) + " s, less than one step of cosim.dt = " +
                                                  fmt(s.cosim.dt) + " s");
      }
      s.cosim.duration = model::step_time_s(s.cosim.steps, s.cosim.dt_ns);
    } else if (static_cast<double>(s.cosim.steps * s.cosim.dt_ns) > length * 1e9 + 0.5) {
      vehicle.fail(s.vehicle.track->format, "the track lasts " + fmt(length) + " s but cosim.duration is " +
                                                fmt(s.cosim.duration) + " s (allowed: at most the track's length, or auto)");
    }
    // Near the pole the interpolation between two fixes could overshoot it: every step checked.
    bool polar = false;
    for (const auto& f : s.vehicle.track->fixes) polar = polar || std::fabs(f.lat) > 85.0 * kDeg;
    for (std::int64_t k = 0; polar && k <= s.cosim.steps; ++k) {
      const double t = model::step_time_s(k, s.cosim.dt_ns);
      const double lat = tracks::sample_track(*s.vehicle.track, t, s.earth).lat;
      if (!(std::fabs(lat) < 90.0 * kDeg)) {
        vehicle.fail(s.vehicle.track->format, "the track interpolated at t = " + fmt(t) + " s reaches latitude " +
                                                  fmt(lat / kDeg) + " deg (allowed |lat| < 90 deg)");
      }
    }
    return;
  }
  if (s.cosim.steps == kAutoSteps) {
    cosim.fail("duration", "value auto needs a recorded track (vehicle: {nmea: FILE} or {gpx: FILE}); "
                           "otherwise a duration > 0 in seconds");
  }
  if (!s.vehicle.replay_path.empty()) return;
  double lat = s.vehicle.start_lat;
  double covered = 0.0;
  std::int64_t covered_ns = 0;
  for (std::size_t i = 0; i < s.vehicle.legs.size(); ++i) {
    const Leg& leg = s.vehicle.legs[i];
    const std::string key = "legs[" + std::to_string(i) + "]";
    const double ns = leg.duration * 1e9;
    const auto whole = static_cast<std::int64_t>(std::llround(ns));
    if (std::fabs(ns - static_cast<double>(whole)) > 1e-3 || whole % s.cosim.dt_ns != 0) {
      vehicle.fail("legs", key + ".duration: " + fmt(leg.duration) +
                               " s is not a whole number of steps of cosim.dt = " + fmt(s.cosim.dt) + " s");
    }
    const tracks::LegKinematics k{lat, leg.speed, leg.course, leg.acceleration, leg.turn_rate};
    const double lat_max = tracks::leg_max_abs_latitude(k, s.earth.radius, leg.duration);
    if (!(lat_max < 90.0 * kDeg)) {
      vehicle.fail("legs", key + ": the leg would take the latitude to " + fmt(lat_max / kDeg) +
                               " deg (allowed |lat| < 90 deg)");
    }
    lat = tracks::leg_latitude(k, s.earth.radius, leg.duration);
    covered += leg.duration;
    covered_ns += whole;
  }
  if (covered_ns < s.cosim.steps * s.cosim.dt_ns) {
    vehicle.fail("legs", "the legs cover " + fmt(covered) + " s but cosim.duration is " + fmt(s.cosim.duration) +
                             " s (the legs must cover the whole run)");
  }
}

std::string directory_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

}  // namespace

const char* to_string(GyroModel model) {
  return model == GyroModel::two_rotor ? "two_rotor" : "single_rotor";
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& source, unsigned required) {
  Scenario s;
  s.source = source;
  s.yaml_text = yaml_text;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) throw ConfigError(source + ": the scenario file is empty");
  const MapReader top(root, "", &s.source);
  s.name = top.text("name");
  if (s.name.empty()) top.fail("name", "must not be empty");

  struct SectionKey {
    Section bit;
    const char* key;
  };
  const SectionKey sections[] = {{kEarth, "earth"},           {kGyrosphere, "gyrosphere"},
                                 {kCorrection, "correction"}, {kStability, "stability"},
                                 {kVehicle, "vehicle"},       {kCosim, "cosim"}};
  for (const auto& sec : sections) {
    if (top.has(sec.key)) {
      s.present |= sec.bit;
    } else if ((required & sec.bit) && sec.bit != kEarth) {
      top.fail(sec.key, "missing required section");
    }
  }
  try {
    if (s.present & kEarth) parse_earth(top.map("earth"), s.earth);
    if (s.present & kGyrosphere) parse_gyrosphere(top.map("gyrosphere"), s.gyrosphere);
    if (s.present & kCorrection) parse_correction(top.map("correction"), s.correction);
    if (s.present & kStability) parse_stability(top.map("stability"), s.stability);
    if (s.present & kCosim) parse_cosim(top.map("cosim"), s.cosim);
    if (top.node("output").IsDefined()) parse_output(top.map("output"), s.output);
    if (s.present & kVehicle) {
      const MapReader vehicle = top.map("vehicle");
      parse_vehicle(vehicle, s.vehicle, directory_of(source));
      if (s.vehicle.replay_path.empty() && !s.vehicle.track) parse_legs(vehicle, &s.source, s.vehicle);
      if (s.present & kCosim) check_vehicle_against_cosim(vehicle, top.map("cosim"), s);
    }
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  top.reject_unknown_keys();
  return s;
}

Scenario load_scenario(const std::string& path, unsigned required) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path + ": cannot read the scenario file");
  return parse_scenario(text.str(), path, required);
}

}  // namespace gyrocosim::config
