#pragma once
// Every DDS call whose result matters goes through these checks: an ignored return
// code is a bug, so a failure becomes an exception that says what was being done.
#include <stdexcept>
#include <string>

#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastrtps/types/TypesBase.h>

namespace gyrocosim::dds {

using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

// A DDS operation failed (the message names the operation and the return code).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Another service failed or was lost: this one stops because of it (exit code 2).
class PeerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// SIGINT or SIGTERM arrived (exit code 128 + signal).
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal_number);
  int signal_number() const { return signal_; }

 private:
  int signal_;
};

const char* return_code_name(const ReturnCode& rc);

// Throws DdsError("<what>: <RETCODE_...>") unless rc is RETCODE_OK.
void check(const ReturnCode& rc, const std::string& what);

// Entity creation returns nullptr on failure.
template <class T>
T* check_created(T* entity, const std::string& what) {
  if (entity == nullptr) throw DdsError("could not create " + what + " (see the Fast DDS log above)");
  return entity;
}

}  // namespace gyrocosim::dds
