#pragma once
// Every program's exit codes: gyro-sim, gyro-stability and the four services (the README's
// table; gyro-standalone-correction, which includes no project header, writes the same
// numbers from it). Here because every program links gyrocosim::config.
namespace gyrocosim {

// The run completed (gyro-stability: the analysis was printed, whether or not the
// conditions hold).
inline constexpr int kExitOk = 0;
// This program failed: its command line, its scenario file, start-up, DDS, physics, a bad
// sample, its output.
inline constexpr int kExitFailed = 1;
// A usage error (an unknown option, a missing or bad value) is this program's own failure
// like a bad scenario file: no retry helps either and no caller acts on them differently,
// so it shares their code. (gyro-sim and gyro-stability used to exit 2, which in the
// services means the next one.)
inline constexpr int kExitUsage = kExitFailed;
// A service stopped because another one failed or was lost: the cause is in that one's log.
inline constexpr int kExitPeerFailed = 2;
// Interrupted by signal n (SIGINT, SIGTERM): 128 + n, as a shell reports it.
inline constexpr int kExitSignalBase = 128;

}  // namespace gyrocosim
