#pragma once
// The scenario file: one YAML file describes a run. It is parsed and validated once;
// every program then reads the sections it needs from this struct.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gyrocosim/model/types.hpp"
#include "gyrocosim/tracks/track.hpp"

namespace gyrocosim::config {

using model::GyroModel;
using model::SolverConfig;

struct GyrosphereConfig {
  GyroModel model = GyroModel::two_rotor;
  model::GyroParams params;  // eps = 0 for single_rotor
  model::GyroAngles initial;
  SolverConfig solver;
};

// A user's plugin law gets its own parameters as name -> number.
struct CorrectionConfig {
  std::string law = "roitenberg1965";
  model::LawGains gains;
  std::string plugin_path;                 // law: plugin
  std::map<std::string, double> params;    // law: plugin
};

struct StabilityConfig {
  double s = 4.0e-5;
  double phi_max = 85.0 * 0.017453292519943295;  // [rad]
  double vn_max = 600.0;
  double ve_max = 600.0;
};

// The speed and course at the leg's start (a leg that omits them starts as the previous one
// ended; resolved here), changing at constant rates over the leg.
struct Leg {
  double duration = 0.0;      // [s], a whole number of communication steps
  double speed = 0.0;         // [m/s], >= 0 over the whole leg
  double course = 0.0;        // [rad], from north, clockwise
  double turn_rate = 0.0;     // [rad/s], positive to starboard (clockwise)
  double acceleration = 0.0;  // [m/s^2]
  bool manoeuvre() const { return turn_rate != 0.0 || acceleration != 0.0; }
};

struct InstrumentErrors {
  double speed_bias = 0.0;   // [m/s]
  double speed_scale = 0.0;  // relative: measured = (1 + scale) * v + bias
  double lat_bias = 0.0;     // [rad]
};

struct VehicleConfig {
  double start_lat = 0.0;  // [rad]
  double start_lon = 0.0;  // [rad]
  std::vector<Leg> legs;
  std::string replay_path;  // a recorded vehicle.csv to play back instead of legs
  // vehicle: {nmea: FILE} or {gpx: FILE}: a recorded track, read and checked at parse time
  // (cosim.duration may be `auto`: the track's length).
  std::shared_ptr<const tracks::Track> track;
  InstrumentErrors instruments;
};

enum class PaceKind { fast, realtime, factor };

struct Pace {
  PaceKind kind = PaceKind::fast;
  double factor = 0.0;  // simulated seconds per wall second (realtime: 1)
};

struct CosimConfig {
  double dt = 0.1;                 // [s]
  double duration = 0.0;           // [s]
  std::int64_t dt_ns = 0;          // derived: dt in integer nanoseconds
  std::int64_t steps = 0;          // derived: duration / dt, exact
  Pace pace;
  double peer_timeout = 30.0;      // [s] start-up wait for peers
  double liveliness_timeout = 5.0; // [s] a silent peer is declared lost after this
};

// output: {formats: [csv, hdf5]}: which files hold the run's tables (default both).
struct OutputConfig {
  bool csv = true;   // truth.csv, measurements.csv, torques.csv, vehicle.csv
  bool hdf5 = true;  // run.h5
};

// Which sections a program needs: a missing needed section is an error; a present
// section is always validated whole.
enum Section : unsigned {
  kEarth = 1u << 0,
  kGyrosphere = 1u << 1,
  kCorrection = 1u << 2,
  kStability = 1u << 3,
  kVehicle = 1u << 4,
  kCosim = 1u << 5,
  kAllSections = 0x3fu,
  // What the co-simulation needs: gyro-sim and every service read one set, so that all
  // accept the same files (earth is always optional).
  kCosimSections = kGyrosphere | kCorrection | kVehicle | kCosim,
};

struct Scenario {
  std::string name;
  std::string source;  // file name, for messages
  model::EarthParams earth;
  GyrosphereConfig gyrosphere;
  CorrectionConfig correction;
  StabilityConfig stability;
  VehicleConfig vehicle;
  CosimConfig cosim;
  OutputConfig output;  // optional in every program's file
  unsigned present = 0;  // Section bits found in the file
  std::string yaml_text; // the file as read, echoed into the run's metadata
};

// Parse and validate; throws ConfigError naming file, key, value and allowed range.
Scenario load_scenario(const std::string& path, unsigned required = kCosimSections);
Scenario parse_scenario(const std::string& yaml_text, const std::string& source,
                        unsigned required = kCosimSections);

// The resolved configuration as a JSON object (SI units, radians), for summary.json.
std::string resolved_json(const Scenario& scenario);

const char* to_string(GyroModel model);

}  // namespace gyrocosim::config
