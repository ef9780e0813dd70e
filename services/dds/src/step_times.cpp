#include "gyrocosim/dds/step_times.hpp"

#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace gyrocosim::dds {

namespace {
constexpr std::size_t kBufferBytes = 64 * 1024;

std::runtime_error file_error(const std::string& what, const std::string& path, int error) {
  return std::runtime_error(std::string(kStepTimesVariable) + "=" + path + ": " + what + ": " +
                            std::strerror(error));
}
}  // namespace

std::unique_ptr<StepTimes> StepTimes::from_environment() {
  const char* path = std::getenv(kStepTimesVariable);
  if (path == nullptr || *path == '\0') return nullptr;
  return std::make_unique<StepTimes>(path);
}

StepTimes::StepTimes(const std::string& path) : path_(path), buffer_(kBufferBytes) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) throw file_error("cannot create the file", path_, errno);
  // Full buffering in our buffer: a write() once per few thousand steps.
  if (std::setvbuf(file_, buffer_.data(), _IOFBF, buffer_.size()) != 0) {
    const int error = errno;
    std::fclose(file_);
    file_ = nullptr;
    throw file_error("cannot set its buffer", path_, error);
  }
}

StepTimes::~StepTimes() {
  if (file_ != nullptr) std::fclose(file_);
}

void StepTimes::mark() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::steady_clock::now().time_since_epoch())
                      .count();
  if (file_ == nullptr) throw std::logic_error(std::string(kStepTimesVariable) + ": mark() after close()");
  if (std::fprintf(file_, "%" PRId64 "\n", static_cast<std::int64_t>(ns)) < 0) {
    throw file_error("writing a step time failed", path_, errno);
  }
}

void StepTimes::close() {
  if (file_ == nullptr) return;
  std::FILE* file = file_;
  file_ = nullptr;
  if (std::fclose(file) != 0) throw file_error("writing the step times failed", path_, errno);
}

}  // namespace gyrocosim::dds
