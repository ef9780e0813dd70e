#include "gyrocosim/dds/test_hooks.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <stdexcept>

namespace gyrocosim::dds {

namespace {

const char* const kLabels[] = {"vehicle", "instruments", "measurements", "records", "torques"};

[[noreturn]] void malformed(const std::string& text, const std::string& why) {
  throw std::invalid_argument(std::string(kCorruptVariable) + "=" + text + ": " + why +
                              " (expected LABEL:STEP:FIELD=VALUE or LABEL:STEP:withhold, test only)");
}

bool parse_integer(const std::string& text, long long& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtoll(text.c_str(), &end, 10);
  return *end == '\0' && errno == 0;
}

}  // namespace

std::optional<Corruption> corruption_for(const char* label, const std::vector<std::string>& fields) {
  const char* env = std::getenv(kCorruptVariable);
  if (env == nullptr || *env == '\0') return std::nullopt;
  const std::string text = env;
  const auto colon1 = text.find(':');
  const auto colon2 = colon1 == std::string::npos ? colon1 : text.find(':', colon1 + 1);
  const bool withhold = colon2 != std::string::npos && text.compare(colon2 + 1, std::string::npos, "withhold") == 0;
  const auto equals = colon2 == std::string::npos || withhold ? std::string::npos : text.find('=', colon2 + 1);
  if (equals == std::string::npos && !withhold) malformed(text, "missing ':' or '='");
  const std::string topic = text.substr(0, colon1);
  const std::string step_text = text.substr(colon1 + 1, colon2 - colon1 - 1);
  if (std::find(std::begin(kLabels), std::end(kLabels), topic) == std::end(kLabels)) {
    malformed(text, "unknown topic '" + topic + "'");
  }
  if (topic != label) return std::nullopt;
  Corruption c;
  long long step = 0;
  if (!parse_integer(step_text, step) || step < 0) malformed(text, "STEP must be an integer >= 0");
  c.step = step;
  c.withhold = withhold;
  if (withhold) return c;
  const std::string field = text.substr(colon2 + 1, equals - colon2 - 1);
  const std::string value = text.substr(equals + 1);
  c.field = field;
  if (field == "step" || field == "run_id") {
    long long header = 0;
    if (!parse_integer(value, header)) malformed(text, "the value of " + field + " must be an integer");
    c.header = static_cast<std::uint64_t>(header);
    return c;
  }
  if (std::find(fields.begin(), fields.end(), field) == fields.end()) {
    malformed(text, "topic '" + topic + "' has no field '" + field + "'");
  }
  if (value == "nan") {
    c.value = std::numeric_limits<double>::quiet_NaN();
  } else if (value == "inf") {
    c.value = std::numeric_limits<double>::infinity();
  } else if (value == "-inf") {
    c.value = -std::numeric_limits<double>::infinity();
  } else {
    char* end = nullptr;
    c.value = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0') malformed(text, "VALUE must be nan, inf, -inf or a number");
  }
  return c;
}

void hang_if_asked() noexcept {
  const char* env = std::getenv(kHangStopVariable);
  if (env == nullptr || std::string(env) != "1") return;
  std::cerr << "TEST ONLY (" << kHangStopVariable << "): hanging on the way out\n";
  for (;;) ::pause();  // until the exit watchdog's alarm
}

}  // namespace gyrocosim::dds
