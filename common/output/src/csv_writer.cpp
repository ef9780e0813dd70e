#include "gyrocosim/output/csv_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>

namespace gyrocosim::output {

namespace {
constexpr auto kMaxFlushDelay = std::chrono::milliseconds(100);

// The shortest decimal that reads back exactly (std::to_chars without a precision):
// locale-free, and 1.6 times faster here than to_chars with 17 digits (itself several
// times faster than snprintf); t = 0.1 reads "0.1", not "0.10000000000000001".
void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
}  // namespace

void append_row(std::string& out, std::int64_t step, double t, const double* values, std::size_t count) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, step);
  out.append(buf, r.ptr);
  out += ',';
  append_number(out, t);
  for (std::size_t i = 0; i < count; ++i) {
    out += ',';
    append_number(out, values[i]);
  }
  out += '\n';
}

std::string format_row(std::int64_t step, double t, const double* values, std::size_t count) {
  std::string row;
  append_row(row, step, t, values, count);
  return row;
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns,
                     std::int64_t flush_interval_rows)
    : path_(path), columns_(columns.size()), flush_interval_(flush_interval_rows),
      last_flush_(std::chrono::steady_clock::now()) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
  for (std::size_t i = 0; i < columns.size(); ++i) pending_ += (i ? "," : "") + columns[i];
  pending_ += '\n';
  flush();
}

CsvWriter::~CsvWriter() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; close() has already reported through its caller when used.
  }
}

void CsvWriter::write_row(std::int64_t step, double t, std::initializer_list<double> values) {
  if (fd_ < 0) throw std::logic_error(path_ + ": write after close");
  if (values.size() + 2 != columns_) throw std::logic_error(path_ + ": wrong number of columns");
  append_row(pending_, step, t, values.begin(), values.size());
  ++rows_;
  ++pending_rows_;
  if (pending_rows_ >= flush_interval_ || std::chrono::steady_clock::now() - last_flush_ >= kMaxFlushDelay) {
    flush();
  }
}

void CsvWriter::flush() {
  std::size_t done = 0;
  while (done < pending_.size()) {
    const ssize_t n = ::write(fd_, pending_.data() + done, pending_.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  pending_.clear();
  pending_rows_ = 0;
  last_flush_ = std::chrono::steady_clock::now();
}

void CsvWriter::close() {
  if (fd_ < 0) return;
  flush();
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    throw std::runtime_error(path_ + ": close failed: " + std::strerror(errno));
  }
}

}  // namespace gyrocosim::output
