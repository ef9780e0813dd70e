#pragma once
// A correction law loaded at run time from a shared library through the C ABI of
// plugin_abi.h (`correction: {law: plugin, path: ..., params: {...}}`).
#include <memory>

#include "gyrocosim/laws/correction_law.hpp"

namespace gyrocosim::laws {

// Throws config::ConfigError when the library cannot be loaded, lacks the entry point, has
// another ABI version or refuses its parameters.
std::unique_ptr<CorrectionLaw> make_plugin_law(const config::Scenario& scenario);

}  // namespace gyrocosim::laws
