#pragma once
// One error type for every way a service stops, with a code that says which (the logger
// and service_main decide by the code, exit.hpp maps it to the exit code). Every DDS call
// whose result matters goes through check(): an ignored return code is a bug.
#include <stdexcept>
#include <string>

#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastrtps/types/TypesBase.h>

namespace gyrocosim::dds {

using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

enum class Errc {
  dds,          // a DDS operation failed, or start-up timed out (this service fails)
  refused,      // this service may not join the run (another run's status, a second
                // instance, protocol or scenario mismatch, a run under way): the run's
                // files are left untouched
  bad_sample,   // a sample read from the wire is out of range, not finite, out of step
  peer_failed,  // another service failed or was lost: this one stops because of it
  interrupted,  // SIGINT or SIGTERM
};

class Error : public std::runtime_error {
 public:
  Error(Errc code, const std::string& what) : std::runtime_error(what), code_(code) {}
  Errc code() const { return code_; }

 private:
  Errc code_;
};

class DdsError : public Error {
 public:
  explicit DdsError(const std::string& what) : Error(Errc::dds, what) {}
};
class Refused : public Error {
 public:
  explicit Refused(const std::string& what) : Error(Errc::refused, what) {}
};
class BadSample : public Error {
 public:
  explicit BadSample(const std::string& what) : Error(Errc::bad_sample, what) {}
};
class PeerError : public Error {
 public:
  explicit PeerError(const std::string& what) : Error(Errc::peer_failed, what) {}
};
class Interrupted : public Error {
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
