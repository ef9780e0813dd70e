#pragma once
#include <stdexcept>

namespace gyrocosim::output {

// A file of the run directory could not be written (ENOSPC, EIO, EROFS, ...): the message
// names the file and the error. The writers catch it to end the run cleanly (no retry helps).
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gyrocosim::output
