#pragma once
// How a service exits: its exit codes (gyrocosim::kExit*, one table for every program in
// config/exit_codes.hpp), and the watchdog that bounds its way out.
//
// Once a service knows it is stopping - it finished, it failed, it was told why it must
// stop, or it was interrupted - what is left (the deliveries of its last samples, the
// logger's last rows and summary, the Fast DDS teardown) takes a few seconds at most.
// Fast DDS 2.9.1 has, in CI, hung there in every participant of a run whose plant failed
// at its first step (> 60 s; never reproduced by hand): past kExitLimit_s the process
// exits with the code it was going to return, saying so. The run's record is on disk by
// then (the logger writes its summary before it deletes its readers); run.sh and the
// tests remove the shared-memory files left.
#include "gyrocosim/config/exit_codes.hpp"

namespace gyrocosim::dds {

inline constexpr unsigned kExitLimit_s = 15;

// The program's name for the watchdog's message; call once, before anything can arm it.
void name_exit_watchdog(const char* program);

// Starts the countdown with `code` as the exit code, unless it runs already.
// Async-safe enough for any thread (Fast DDS's receive threads included).
void arm_exit_watchdog(int code) noexcept;

// The exit code the watchdog uses from now on (the service's own, once it is known).
void set_exit_watchdog_code(int code) noexcept;

}  // namespace gyrocosim::dds
