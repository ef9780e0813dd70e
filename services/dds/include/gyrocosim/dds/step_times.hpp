#pragma once
// The plant's own clock of the lockstep, for deploy/bench.sh:
//   GYROCOSIM_STEP_TIMES=FILE
// makes gyro-plant write one line per step to FILE: the steady clock in ns at the moment
// the step's integration starts, i.e. once its torques have arrived (the instant a perf
// uprobe on its CVode call would see, without the trap's cost). Unset in normal use.
// Written as it goes through a 64 KiB buffer, so memory stays flat however long the run.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace gyrocosim::dds {

inline constexpr const char* kStepTimesVariable = "GYROCOSIM_STEP_TIMES";

class StepTimes {
 public:
  // The file GYROCOSIM_STEP_TIMES names (created or truncated), or nullptr if it is unset
  // or empty. Throws std::runtime_error naming the variable and the file if it cannot open it.
  static std::unique_ptr<StepTimes> from_environment();

  explicit StepTimes(const std::string& path);
  ~StepTimes();  // closes the file if close() was not called (errors then go unreported)
  StepTimes(const StepTimes&) = delete;
  StepTimes& operator=(const StepTimes&) = delete;

  // Appends the current time. Throws if the write fails.
  void mark();
  // Flushes and closes. Throws if that fails (a full disk, say).
  void close();

 private:
  std::string path_;
  std::vector<char> buffer_;
  std::FILE* file_ = nullptr;
};

}  // namespace gyrocosim::dds
