#pragma once
// One CSV file of the run directory: a header, then one complete row per step.
// Numbers are printed as the shortest decimal that reads back exactly.
// Rows are buffered and handed to the kernel whole, at least every `flush_interval_rows`
// rows and every 100 ms of wall time (checked when a row is written; call flush() when
// idle), so a crash of the writing process leaves complete rows only and loses at most
// the last fraction of a second.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <vector>

namespace gyrocosim::output {

std::string format_row(std::int64_t step, double t, const double* values, std::size_t count);

class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& columns,
            std::int64_t flush_interval_rows = 64);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void write_row(std::int64_t step, double t, std::initializer_list<double> values);
  void flush();
  void close();
  std::int64_t rows() const { return rows_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::size_t columns_ = 0;
  std::int64_t flush_interval_ = 64;
  std::int64_t rows_ = 0;
  int fd_ = -1;
  std::string pending_;
  std::int64_t pending_rows_ = 0;
  std::chrono::steady_clock::time_point last_flush_;
};

}  // namespace gyrocosim::output
