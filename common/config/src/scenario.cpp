#include "gyrocosim/config/scenario.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "gyrocosim/config/error.hpp"
#include "yaml_reader.hpp"

namespace gyrocosim::config {

namespace {

using detail::MapReader;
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
  if (r.has("replay")) {
    v.replay_path = r.text("replay");
    if (!v.replay_path.empty() && v.replay_path[0] != '/') v.replay_path = source_dir + v.replay_path;
    if (r.has("legs") || r.has("start")) r.fail("replay", "replay excludes 'start' and 'legs'");
  } else {
    const MapReader start = r.map("start");
    v.start_lat = start.number("lat_deg", detail::open(-90.0, 90.0)) * kDeg;
    v.start_lon = start.number_or("lon_deg", 0.0, Range{-360.0, 360.0, false, false}) * kDeg;
    start.reject_unknown_keys();
    const YAML::Node legs = r.node("legs");
    if (!legs.IsDefined() || !legs.IsSequence() || legs.size() == 0) {
      r.fail("legs", "must be a non-empty list of {duration, speed, course_deg}");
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

void parse_legs(const MapReader& r, const std::string* source, VehicleConfig& v) {
  const YAML::Node legs = r.node("legs");
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const MapReader leg(legs[i], r.key_path("legs") + "[" + std::to_string(i) + "]", source);
    Leg l;
    l.duration = leg.number("duration", detail::positive());
    l.speed = leg.number("speed", detail::non_negative());
    l.course = leg.number("course_deg", Range{-360.0, 360.0, false, false}) * kDeg;
    leg.reject_unknown_keys();
    v.legs.push_back(l);
  }
}

void parse_cosim(const MapReader& r, CosimConfig& c) {
  c.dt = r.number("dt", detail::positive());
  c.duration = r.number("duration", detail::positive());
  c.dt_ns = to_ns(r, "dt", c.dt);
  if (c.dt_ns <= 0) r.fail("dt", "value " + fmt(c.dt) + " s is below 1 ns");
  const std::int64_t duration_ns = to_ns(r, "duration", c.duration);
  if (duration_ns % c.dt_ns != 0) {
    r.fail("duration", "value " + fmt(c.duration) + " s is not a whole number of steps of dt = " + fmt(c.dt) + " s");
  }
  c.steps = duration_ns / c.dt_ns;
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

// Checks that need several sections: legs cover the run, start on step boundaries,
// and never take the latitude to +-90 deg.
void check_vehicle_against_cosim(const MapReader& vehicle, const Scenario& s) {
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
    const double lat_end = lat + leg.speed * std::cos(leg.course) * leg.duration / s.earth.radius;
    if (!(std::fabs(lat_end) < 90.0 * kDeg)) {
      vehicle.fail("legs", key + ": the leg would take the latitude to " + fmt(lat_end / kDeg) +
                               " deg (allowed |lat| < 90 deg)");
    }
    lat = lat_end;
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
      if (s.vehicle.replay_path.empty()) parse_legs(vehicle, &s.source, s.vehicle);
      if (s.present & kCosim) check_vehicle_against_cosim(vehicle, s);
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
