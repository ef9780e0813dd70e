#pragma once
// The interface every correction law implements, and the registry that picks one by
// the scenario's `correction.law`.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/model/types.hpp"

namespace gyrocosim::laws {

class CorrectionLaw {
 public:
  virtual ~CorrectionLaw() = default;
  virtual const std::string& name() const = 0;
  // The four torques from what the correction computer sees at time t [s].
  // Implementations may throw; the caller checks the result is finite.
  virtual model::Torques torques(const model::Measurement& measured, const model::Instruments& instruments,
                                 double t) = 0;
};

using LawFactory = std::function<std::unique_ptr<CorrectionLaw>(const config::Scenario&)>;

// Registry by name. Built in: roitenberg1965, speed_uncorrected, single_rotor.
void register_law(const std::string& name, LawFactory factory);
std::vector<std::string> registered_laws();
// Throws config::ConfigError for an unknown law, bad parameters or a law that does not
// fit the scenario's gyrosphere model.
std::unique_ptr<CorrectionLaw> make_law(const config::Scenario& scenario);

// Throws std::runtime_error naming the law, the time and the torque if any is not finite.
void check_finite(const model::Torques& torques, const std::string& law, double t);

}  // namespace gyrocosim::laws
