#include "gyrocosim/output/csv_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

namespace gyrocosim::output {

namespace {
// The shortest decimal that reads back exactly (std::to_chars without a precision):
// locale-free, and 1.6 times faster here than to_chars with 17 digits (itself several
// times faster than snprintf); t = 0.1 reads "0.1", not "0.10000000000000001".
char* put_number(char* p, double v) { return std::to_chars(p, p + 32, v).ptr; }

void append_row(std::string& out, std::int64_t step, double t, const double* values, std::size_t count) {
  // At most 20 characters for the step, 24 per number, one separator each: format in place.
  const std::size_t old = out.size();
  out.resize(old + 21 + 25 * (count + 1));
  char* const begin = out.data() + old;
  char* p = std::to_chars(begin, begin + 20, step).ptr;
  *p++ = ',';
  p = put_number(p, t);
  for (std::size_t i = 0; i < count; ++i) {
    *p++ = ',';
    p = put_number(p, values[i]);
  }
  *p++ = '\n';
  out.resize(static_cast<std::size_t>(p - out.data()));
}
}  // namespace

std::string format_row(std::int64_t step, double t, const double* values, std::size_t count) {
  std::string row;
  append_row(row, step, t, values, count);
  return row;
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns)
    : path_(path), columns_(columns.size()) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw WriteError(path + ": cannot create: " + std::strerror(errno));
  for (std::size_t i = 0; i < columns.size(); ++i) pending_ += (i ? "," : "") + columns[i];
  pending_ += '\n';
  try {
    flush();
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
  rows_ = rows_before_ = 0;  // the header is no row
  pending_.reserve(1 << 16);
}

CsvWriter::~CsvWriter() {
  if (fd_ >= 0) ::close(fd_);  // without a flush: close() writes, the destructor only releases
}

void CsvWriter::write_row(std::int64_t step, double t, const double* values, std::size_t count) {
  if (fd_ < 0) throw std::logic_error(path_ + ": write after close");
  if (count + 2 != columns_) throw std::logic_error(path_ + ": wrong number of columns");
  append_row(pending_, step, t, values, count);
  ++pending_rows_;
}

void CsvWriter::truncate_to(std::uint64_t size, const std::string& why) {
  if (::ftruncate(fd_, static_cast<off_t>(size)) != 0) {
    throw WriteError(path_ + ": " + why + "; truncating it back to its last complete row (" + std::to_string(size) +
                     " bytes) failed too: " + std::strerror(errno) + " (the file may end in a partial row)");
  }
}

void CsvWriter::flush() {
  if (pending_.empty()) return;
  if (fd_ < 0) throw std::logic_error(path_ + ": write after close");
  std::size_t done = 0;
  while (done < pending_.size()) {
    const ssize_t n = ::pwrite(fd_, pending_.data() + done, pending_.size() - done, static_cast<off_t>(size_ + done));
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      const std::string why = std::string("write failed: ") + (n < 0 ? std::strerror(errno) : "no progress");
      // A short write may have left part of a row: back to the last complete one.
      if (done > 0) truncate_to(size_, why);
      throw WriteError(path_ + ": " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  size_before_ = size_;
  rows_before_ = rows_;
  size_ += done;
  rows_ += pending_rows_;
  pending_.clear();
  pending_rows_ = 0;
}

void CsvWriter::start_writeback() {
  // Its failure is only a lost head start: the fsync reports any error of the write-back.
  if (fd_ >= 0) (void)::sync_file_range(fd_, 0, 0, SYNC_FILE_RANGE_WRITE);
}

void CsvWriter::undo_last_flush() {
  discard_pending();
  if (fd_ < 0 || size_ == size_before_) return;
  truncate_to(size_before_, "rolled back with the other tables");
  size_ = size_before_;
  rows_ = rows_before_;
}

void CsvWriter::discard_pending() {
  pending_.clear();
  pending_rows_ = 0;
}

void CsvWriter::close() {
  if (fd_ < 0) return;
  flush();
  const int fd = fd_;
  fd_ = -1;
  const bool synced = ::fsync(fd) == 0;
  const int error = errno;
  if (::close(fd) != 0 || !synced) {
    throw WriteError(path_ + ": close failed: " + std::strerror(synced ? errno : error));
  }
}

}  // namespace gyrocosim::output
