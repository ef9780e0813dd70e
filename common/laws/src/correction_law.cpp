#include "gyrocosim/laws/correction_law.hpp"

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/laws/plugin_law.hpp"
#include "gyrocosim/laws/roitenberg1965.hpp"

namespace gyrocosim::laws {
namespace {

std::string number_text(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

[[noreturn]] void config_error(const config::Scenario& scenario, const std::string& key,
                               const std::string& message) {
  throw config::ConfigError(scenario.source + ": " + key + ": " + message);
}

void require_model(const config::Scenario& scenario, const std::string& law, model::GyroModel needed) {
  const model::GyroModel actual = scenario.gyrosphere.model;
  if (actual != needed) {
    config_error(scenario, "correction.law",
                 "law '" + law + "' requires gyrosphere.model " + config::to_string(needed) +
                     ", but the scenario has " + config::to_string(actual));
  }
}

void require_gains(const config::Scenario& scenario) {
  const model::LawGains& g = scenario.correction.gains;
  if (!(std::isfinite(g.K) && g.K > 0.0)) {
    config_error(scenario, "correction.K", "value " + number_text(g.K) + " is out of range; allowed > 0");
  }
  if (!(std::isfinite(g.mu) && g.mu >= 0.0)) {
    config_error(scenario, "correction.mu", "value " + number_text(g.mu) + " is out of range; allowed >= 0");
  }
  if (!(std::isfinite(g.sigma) && g.sigma >= 0.0)) {
    config_error(scenario, "correction.sigma",
                 "value " + number_text(g.sigma) + " is out of range; allowed >= 0");
  }
}

// (1.2)-(1.3) with the instruments' speed and latitude; `use_speed` false gives the classical,
// speed-uncorrected compass (v = 0).
class RoitenbergLaw final : public CorrectionLaw {
 public:
  RoitenbergLaw(std::string name, const RoitenbergConstants& constants, bool use_speed)
      : name_(std::move(name)), constants_(constants), use_speed_(use_speed) {}
  const std::string& name() const override { return name_; }
  model::Torques torques(const model::Measurement& measured, const model::Instruments& instruments,
                         double /*t*/) override {
    return roitenberg1965(constants_, measured, use_speed_ ? instruments.speed : 0.0, instruments.lat);
  }

 private:
  std::string name_;
  RoitenbergConstants constants_;
  bool use_speed_;
};

// Section 3: only M_zeta and M_x* of (1.2), with eps = 0 (H = 2B).
class SingleRotorLaw final : public CorrectionLaw {
 public:
  explicit SingleRotorLaw(const RoitenbergConstants& constants) : constants_(constants) {}
  const std::string& name() const override { return name_; }
  model::Torques torques(const model::Measurement& measured, const model::Instruments& instruments,
                         double /*t*/) override {
    const model::Torques full = roitenberg1965(constants_, measured, instruments.speed, instruments.lat);
    model::Torques t;
    t.m_zeta = full.m_zeta;
    t.m_xstar = full.m_xstar;
    return t;  // M_z = M_y1 = 0
  }

 private:
  std::string name_ = "single_rotor";
  RoitenbergConstants constants_;
};

LawFactory roitenberg_factory(const std::string& name, bool use_speed) {
  return [name, use_speed](const config::Scenario& s) -> std::unique_ptr<CorrectionLaw> {
    require_model(s, name, model::GyroModel::two_rotor);
    require_gains(s);
    const RoitenbergConstants c = roitenberg_constants(s.gyrosphere.params, s.correction.gains, s.earth);
    return std::make_unique<RoitenbergLaw>(name, c, use_speed);
  };
}

std::unique_ptr<CorrectionLaw> make_single_rotor(const config::Scenario& s) {
  require_model(s, "single_rotor", model::GyroModel::single_rotor);
  require_gains(s);
  model::GyroParams gyro = s.gyrosphere.params;
  gyro.epsilon = 0.0;  // section 3
  return std::make_unique<SingleRotorLaw>(roitenberg_constants(gyro, s.correction.gains, s.earth));
}

// Function-local so that it exists before any caller; std::map keeps the names sorted, so
// listings are deterministic. Not thread-safe for register_law: register before running.
std::map<std::string, LawFactory>& registry() {
  static std::map<std::string, LawFactory> laws = {
      {"roitenberg1965", roitenberg_factory("roitenberg1965", true)},
      {"speed_uncorrected", roitenberg_factory("speed_uncorrected", false)},
      {"single_rotor", &make_single_rotor},
  };
  return laws;
}

std::string known_laws() {
  std::string list;
  for (const auto& entry : registry()) list += (list.empty() ? "" : ", ") + entry.first;
  return list;
}

}  // namespace

void register_law(const std::string& name, LawFactory factory) {
  if (name.empty() || name == "plugin") {
    throw std::invalid_argument("register_law: the name '" + name + "' is reserved or empty");
  }
  if (!factory) throw std::invalid_argument("register_law: law '" + name + "' has no factory");
  if (!registry().emplace(name, std::move(factory)).second) {
    throw std::invalid_argument("register_law: law '" + name + "' is already registered");
  }
}

std::vector<std::string> registered_laws() {
  std::vector<std::string> names;
  for (const auto& entry : registry()) names.push_back(entry.first);
  return names;
}

std::unique_ptr<CorrectionLaw> make_law(const config::Scenario& scenario) {
  const std::string& law = scenario.correction.law;
  if (law == "plugin") return make_plugin_law(scenario);
  const auto found = registry().find(law);
  if (found == registry().end()) {
    config_error(scenario, "correction.law",
                 "unknown law '" + law + "'; known laws: " + known_laws() + ", and plugin (with correction.path)");
  }
  std::unique_ptr<CorrectionLaw> made = found->second(scenario);
  if (!made) config_error(scenario, "correction.law", "the factory of law '" + law + "' returned nothing");
  return made;
}

void check_finite(const model::Torques& torques, const std::string& law, double t) {
  const std::pair<const char*, double> named[] = {
      {"M_zeta", torques.m_zeta}, {"M_x*", torques.m_xstar}, {"M_z", torques.m_z}, {"M_y1", torques.m_y1}};
  for (const auto& [name, value] : named) {
    if (!std::isfinite(value)) {
      throw std::runtime_error("correction law '" + law + "' at t = " + number_text(t) + " s: torque " +
                               name + " = " + number_text(value) + " is not finite");
    }
  }
}

}  // namespace gyrocosim::laws
