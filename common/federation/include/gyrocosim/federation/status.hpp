#pragma once
// What a member says of itself on the status topic, as the protocol core sees it: the
// IDL's Status with its enums as the raw numbers read from the wire, checked by
// check_status() before anything else looks at them.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace gyrocosim::federation {

// The loop's members; the IDL's Role enum has the same values in the same order.
enum class Role : std::uint8_t { trajectory, plant, correction, logger };
inline constexpr std::array<Role, 4> kLoopRoles = {Role::trajectory, Role::plant, Role::correction, Role::logger};

// The IDL's State enum, same values and order (see idl/gyrocosim_topics.idl for each).
enum class State : std::uint8_t { starting, ready, running, done, finished, failed, stopped };
inline constexpr std::int64_t kStateCount = 7;

const char* role_name(Role role);
const char* state_name(State state);

// The bounds of the IDL's strings.
inline constexpr std::size_t kInstanceMax = 63;
inline constexpr std::size_t kMessageMax = 255;

// Who wrote a sample: the 16 bytes of the writer's GUID (participant prefix, then entity).
struct WriterId {
  std::array<std::uint8_t, 16> bytes{};
  bool same_participant(const WriterId& other) const;
  bool operator==(const WriterId& other) const { return bytes == other.bytes; }
};

// A Status sample as received: nothing in it is trusted yet.
struct WireStatus {
  std::uint32_t protocol_version = 0;
  std::uint64_t run_id = 0;
  std::uint64_t scenario_hash = 0;
  std::int64_t role = 0;   // the enum's value on the wire
  std::int64_t state = 0;
  std::int64_t step = -1;
  std::int64_t steps = 0;
  std::string instance;
  std::string message;
};

// A Status whose role and state are known values and whose fields are in range.
struct Status {
  std::uint32_t protocol_version = 0;
  std::uint64_t run_id = 0;
  std::uint64_t scenario_hash = 0;
  Role role = Role::trajectory;
  State state = State::starting;
  std::int64_t step = -1;   // last step completed, -1 none yet
  std::int64_t steps = 0;   // the run's last step N
  std::string instance;     // program@host:pid, 1 to kInstanceMax printable characters
  std::string message;
};

// The checked Status, or what is wrong with it (naming the field and the value, strings
// escaped): role and state known, instance 1..kInstanceMax characters, message at most
// kMessageMax, step in [-1, last_step] and steps == last_step (a sample of this run).
struct Checked {
  std::optional<Status> status;
  std::string error;
};
Checked check_status(const WireStatus& wire, std::int64_t last_step);

// `text` with every byte outside printable ASCII written as \xNN (and \ as \\): what comes
// from the wire reaches a log or a terminal only this way.
std::string escaped(const std::string& text);

}  // namespace gyrocosim::federation
