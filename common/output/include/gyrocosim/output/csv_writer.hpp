#pragma once
// One CSV file of the run directory: a header, then one complete row per step.
// Numbers are printed as the shortest decimal that reads back exactly.
// Rows are buffered and handed to the kernel whole when flush() is called (RunTables
// flushes all four tables together, at step boundaries). A failed or short write (ENOSPC,
// EIO, EROFS) truncates the file back to its size before that flush, so the file always
// ends at a complete row, and throws WriteError naming the file and the error.
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include "gyrocosim/output/write_error.hpp"

namespace gyrocosim::output {

std::string format_row(std::int64_t step, double t, const double* values, std::size_t count);

class CsvWriter {
 public:
  // Creates (truncates) the file and writes the header at once.
  CsvWriter(const std::string& path, const std::vector<std::string>& columns);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void write_row(std::int64_t step, double t, const double* values, std::size_t count);
  void write_row(std::int64_t step, double t, std::initializer_list<double> values) {
    write_row(step, t, values.begin(), values.size());
  }
  std::int64_t pending_rows() const { return pending_rows_; }
  // Hands the buffered rows to the kernel; on failure the file is truncated back to its
  // size before this call and WriteError is thrown (the rows stay buffered).
  void flush();
  // Truncates the file back to its size before the last successful flush() and drops what
  // is buffered: used when another table of the same flush failed, so the tables agree.
  // Throws WriteError when the truncation itself fails.
  void undo_last_flush();
  // Drops what is buffered and not flushed (the run failed: nothing more is written).
  void discard_pending();
  // Starts the kernel's write-back of the whole file without waiting for it (close() then
  // waits for it): the tables' write-backs run together, not one fsync after the other.
  void start_writeback();
  // Flushes, fsyncs and closes (fsync reports a write-back error, e.g. EIO, as WriteError).
  void close();
  std::int64_t rows() const { return rows_; }  // rows on disk
  const std::string& path() const { return path_; }

 private:
  void truncate_to(std::uint64_t size, const std::string& why);
  std::string path_;
  std::size_t columns_ = 0;
  std::int64_t rows_ = 0;          // rows handed to the kernel
  std::int64_t rows_before_ = 0;   // ... before the last successful flush
  std::uint64_t size_ = 0;         // the file's size: the end of its last complete row
  std::uint64_t size_before_ = 0;  // ... before the last successful flush
  int fd_ = -1;
  std::string pending_;
  std::int64_t pending_rows_ = 0;
};

}  // namespace gyrocosim::output
