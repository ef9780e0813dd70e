#pragma once
#include <stdexcept>
#include <string>

namespace gyrocosim::config {

// A configuration error: the message names the file, the key, the value and what is allowed.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gyrocosim::config
