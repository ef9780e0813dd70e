#include <sstream>

#include "gyrocosim/config/json.hpp"
#include "gyrocosim/config/scenario.hpp"

namespace gyrocosim::config {

namespace {
const char* pace_name(PaceKind k) {
  switch (k) {
    case PaceKind::fast: return "fast";
    case PaceKind::realtime: return "realtime";
    case PaceKind::factor: return "factor";
  }
  return "?";
}
}  // namespace

std::string resolved_json(const Scenario& s) {
  const auto n = [](double v) { return json_number(v); };
  std::ostringstream o;
  o << "{\"name\": " << json_quote(s.name) << ", \"source\": " << json_quote(s.source)
    << ", \"units\": \"SI, angles in radians\"";
  o << ", \"earth\": {\"rotation_rate\": " << n(s.earth.rotation_rate) << ", \"radius\": " << n(s.earth.radius)
    << "}";
  if (s.present & kGyrosphere) {
    const auto& g = s.gyrosphere;
    o << ", \"gyrosphere\": {\"model\": " << json_quote(to_string(g.model)) << ", \"B\": " << n(g.params.B)
      << ", \"epsilon\": " << n(g.params.epsilon) << ", \"kappa\": " << n(g.params.kappa)
      << ", \"initial\": {\"alpha\": " << n(g.initial.alpha) << ", \"beta\": " << n(g.initial.beta)
      << ", \"gamma\": " << n(g.initial.gamma) << ", \"delta\": " << n(g.initial.delta) << "}"
      << ", \"solver\": {\"rtol\": " << n(g.solver.rtol) << ", \"atol\": " << n(g.solver.atol)
      << ", \"max_steps\": " << g.solver.max_steps << ", \"initial_step\": " << n(g.solver.initial_step) << "}}";
  }
  if (s.present & kCorrection) {
    const auto& c = s.correction;
    o << ", \"correction\": {\"law\": " << json_quote(c.law) << ", \"K\": " << n(c.gains.K)
      << ", \"mu\": " << n(c.gains.mu) << ", \"sigma\": " << n(c.gains.sigma);
    if (!c.plugin_path.empty()) o << ", \"path\": " << json_quote(c.plugin_path);
    o << ", \"params\": {";
    bool first = true;
    for (const auto& kv : c.params) {
      o << (first ? "" : ", ") << json_quote(kv.first) << ": " << n(kv.second);
      first = false;
    }
    o << "}}";
  }
  if (s.present & kStability) {
    const auto& st = s.stability;
    o << ", \"stability\": {\"s\": " << n(st.s) << ", \"phi_max\": " << n(st.phi_max)
      << ", \"vn_max\": " << n(st.vn_max) << ", \"ve_max\": " << n(st.ve_max) << "}";
  }
  if (s.present & kVehicle) {
    const auto& v = s.vehicle;
    o << ", \"vehicle\": {";
    if (!v.replay_path.empty()) {
      o << "\"replay\": " << json_quote(v.replay_path);
    } else if (v.track) {
      const auto& t = *v.track;
      o << json_quote(t.format) << ": " << json_quote(t.path) << ", \"fixes\": " << t.fixes.size()
        << ", \"max_gap\": " << n(t.max_gap) << ", \"track_duration\": " << n(t.duration()) << ", \"start_utc_s\": " << n(t.start_utc_s)
        << ", \"speed_log_readings\": " << t.log.size() << ", \"skipped\": {\"invalid\": " << t.skipped.invalid
        << ", \"void_fix\": " << t.skipped.void_fix << ", \"out_of_order\": " << t.skipped.out_of_order
        << ", \"other\": " << t.skipped.other << "}";
    } else {
      o << "\"start\": {\"lat\": " << n(v.start_lat) << ", \"lon\": " << n(v.start_lon) << "}, \"legs\": [";
      for (std::size_t i = 0; i < v.legs.size(); ++i) {
        o << (i ? ", " : "") << "{\"duration\": " << n(v.legs[i].duration) << ", \"speed\": " << n(v.legs[i].speed)
          << ", \"course\": " << n(v.legs[i].course) << ", \"turn_rate\": " << n(v.legs[i].turn_rate)
          << ", \"acceleration\": " << n(v.legs[i].acceleration) << "}";
      }
      o << "]";
    }
    o << ", \"instruments\": {\"speed_bias\": " << n(v.instruments.speed_bias)
      << ", \"speed_scale\": " << n(v.instruments.speed_scale) << ", \"lat_bias\": " << n(v.instruments.lat_bias)
      << "}}";
  }
  if (s.present & kCosim) {
    const auto& c = s.cosim;
    o << ", \"cosim\": {\"dt\": " << n(c.dt) << ", \"dt_ns\": " << c.dt_ns << ", \"duration\": " << n(c.duration)
      << ", \"steps\": " << c.steps << ", \"pace\": " << json_quote(pace_name(c.pace.kind))
      << ", \"pace_factor\": " << n(c.pace.factor) << ", \"peer_timeout\": " << n(c.peer_timeout)
      << ", \"liveliness_timeout\": " << n(c.liveliness_timeout) << "}";
  }
  o << "}";
  return o.str();
}

}  // namespace gyrocosim::config
