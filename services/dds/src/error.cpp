#include "gyrocosim/dds/error.hpp"

#include <csignal>

namespace gyrocosim::dds {

namespace {
std::string signal_text(int signal_number) {
  if (signal_number == SIGINT) return "interrupted by SIGINT";
  if (signal_number == SIGTERM) return "interrupted by SIGTERM";
  return "interrupted by signal " + std::to_string(signal_number);
}
}  // namespace

Interrupted::Interrupted(int signal_number)
    : Error(Errc::interrupted, signal_text(signal_number)), signal_(signal_number) {}

const char* return_code_name(const ReturnCode& rc) {
  switch (rc()) {
    case ReturnCode::RETCODE_OK: return "RETCODE_OK";
    case ReturnCode::RETCODE_ERROR: return "RETCODE_ERROR";
    case ReturnCode::RETCODE_UNSUPPORTED: return "RETCODE_UNSUPPORTED";
    case ReturnCode::RETCODE_BAD_PARAMETER: return "RETCODE_BAD_PARAMETER";
    case ReturnCode::RETCODE_PRECONDITION_NOT_MET: return "RETCODE_PRECONDITION_NOT_MET";
    case ReturnCode::RETCODE_OUT_OF_RESOURCES: return "RETCODE_OUT_OF_RESOURCES";
    case ReturnCode::RETCODE_NOT_ENABLED: return "RETCODE_NOT_ENABLED";
    case ReturnCode::RETCODE_IMMUTABLE_POLICY: return "RETCODE_IMMUTABLE_POLICY";
    case ReturnCode::RETCODE_INCONSISTENT_POLICY: return "RETCODE_INCONSISTENT_POLICY";
    case ReturnCode::RETCODE_ALREADY_DELETED: return "RETCODE_ALREADY_DELETED";
    case ReturnCode::RETCODE_TIMEOUT: return "RETCODE_TIMEOUT";
    case ReturnCode::RETCODE_NO_DATA: return "RETCODE_NO_DATA";
    case ReturnCode::RETCODE_ILLEGAL_OPERATION: return "RETCODE_ILLEGAL_OPERATION";
    case ReturnCode::RETCODE_NOT_ALLOWED_BY_SECURITY: return "RETCODE_NOT_ALLOWED_BY_SECURITY";
    default: return "RETCODE_(unknown)";
  }
}

void check(const ReturnCode& rc, const std::string& what) {
  if (rc != ReturnCode::RETCODE_OK) throw DdsError(what + ": " + return_code_name(rc));
}

}  // namespace gyrocosim::dds
