#include "gyrocosim/federation/status.hpp"

#include <algorithm>
#include <cstdio>

namespace gyrocosim::federation {

const char* role_name(Role role) {
  switch (role) {
    case Role::trajectory: return "trajectory";
    case Role::plant: return "plant";
    case Role::correction: return "correction";
    case Role::logger: return "logger";
  }
  return "?";
}

const char* state_name(State state) {
  switch (state) {
    case State::starting: return "STARTING";
    case State::ready: return "READY";
    case State::running: return "RUNNING";
    case State::done: return "DONE";
    case State::finished: return "FINISHED";
    case State::failed: return "FAILED";
    case State::stopped: return "STOPPED";
  }
  return "?";
}

bool WriterId::same_participant(const WriterId& other) const {
  return std::equal(bytes.begin(), bytes.begin() + 12, other.bytes.begin());
}

std::string escaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (unsigned char c : text) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char code[8];
      std::snprintf(code, sizeof code, "\\x%02x", c);
      out += code;
    }
  }
  return out;
}

Checked check_status(const WireStatus& wire, std::int64_t last_step) {
  auto bad = [](const std::string& what) { return Checked{std::nullopt, what}; };
  if (wire.role < 0 || wire.role >= static_cast<std::int64_t>(kLoopRoles.size())) {
    return bad("unknown role " + std::to_string(wire.role) + " (0 to 3 allowed)");
  }
  if (wire.state < 0 || wire.state >= kStateCount) {
    return bad("unknown state " + std::to_string(wire.state) + " (0 to " + std::to_string(kStateCount - 1) +
               " allowed)");
  }
  if (wire.instance.empty() || wire.instance.size() > kInstanceMax) {
    return bad("instance '" + escaped(wire.instance) + "' of " + std::to_string(wire.instance.size()) +
               " characters (1 to " + std::to_string(kInstanceMax) + " allowed)");
  }
  if (escaped(wire.instance) != wire.instance) {
    return bad("instance '" + escaped(wire.instance) + "' has characters outside printable ASCII");
  }
  if (wire.message.size() > kMessageMax) {
    return bad("message of " + std::to_string(wire.message.size()) + " characters (at most " +
               std::to_string(kMessageMax) + ")");
  }
  if (wire.steps != last_step) {
    return bad("steps " + std::to_string(wire.steps) + " (this run's last step is " + std::to_string(last_step) +
               ")");
  }
  if (wire.step < -1 || wire.step > last_step) {
    return bad("step " + std::to_string(wire.step) + " (-1 to " + std::to_string(last_step) + " allowed)");
  }
  Status s;
  s.protocol_version = wire.protocol_version;
  s.run_id = wire.run_id;
  s.scenario_hash = wire.scenario_hash;
  s.role = static_cast<Role>(wire.role);
  s.state = static_cast<State>(wire.state);
  s.step = wire.step;
  s.steps = wire.steps;
  s.instance = wire.instance;
  s.message = wire.message;
  return Checked{s, {}};
}

}  // namespace gyrocosim::federation
