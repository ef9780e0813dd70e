#include "gyrocosim/dds/command_line.hpp"

#include <cctype>
#include <cmath>
#include <stdexcept>

namespace gyrocosim::dds {

std::string value_of(int argc, char** argv, int& i) {
  if (i + 1 >= argc) throw std::invalid_argument(std::string(argv[i]) + " needs a value");
  return argv[++i];
}

long long parse_integer(const std::string& option, const std::string& text, long long lo, long long hi) {
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(text, &used, 10);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || value < lo || value > hi) {
    throw std::invalid_argument(option + " " + text + ": expected an integer in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  }
  return value;
}

std::uint64_t parse_run_id(const std::string& text) {
  const bool hex = text.rfind("0x", 0) == 0 || text.rfind("0X", 0) == 0;
  const std::string digits = hex ? text.substr(2) : text;
  std::size_t used = 0;
  unsigned long long value = 0;
  try {
    // stoull would take a sign or leading spaces: the first character must be a digit.
    if (!digits.empty() && std::isxdigit(static_cast<unsigned char>(digits[0]))) {
      value = std::stoull(digits, &used, hex ? 16 : 10);
    }
  } catch (const std::exception&) {
    used = 0;
  }
  if (digits.empty() || used != digits.size()) {
    throw std::invalid_argument("--run-id " + text + ": expected an unsigned 64-bit integer (decimal or 0x hex)");
  }
  return value;
}

double parse_seconds(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(option + " " + text + ": expected a positive number of seconds");
  }
  return value;
}

}  // namespace gyrocosim::dds
