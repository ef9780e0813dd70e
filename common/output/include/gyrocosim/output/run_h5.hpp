#pragma once
// run.h5: the run's tables in one HDF5 file (Debian's HDF5 C API), for h5py, MATLAB and
// HDFView. One group per table, one 1-D dataset per column (the step int64, the others
// float64, the same numbers as the CSVs), each with a `units` attribute; chunked (1024
// rows), shuffle + gzip level 1 for every full chunk. The root carries the scenario name, the resolved configuration,
// the scenario text, the program version, dt_ns, and status and error ("running" and ""
// until close() writes how the run ended).
// Crash safety: once its datasets exist the file is written in SWMR mode, so every flush()
// leaves a file that a reader opens (h5py.File(path, "r", swmr=True)) with every row
// flushed so far, even while the writer runs or after it was killed.
#include <cstdint>
#include <string>
#include <vector>

#include "gyrocosim/config/scenario.hpp"

namespace gyrocosim::output {

struct Column {
  const char* name;   // as in the CSV header
  const char* units;  // the dataset's `units` attribute
};
struct TableSpec {
  const char* name;              // the CSV's base name and the HDF5 group
  std::vector<Column> columns;   // step and t first
};

class RunH5 {
 public:
  // reopen_rows: all tables' rows between two reopenings for SWMR writing, which bound the
  // memory HDF5 holds (~180 bytes a row) and take a millisecond or two each (reopen()).
  static constexpr std::uint64_t kReopenRows = 16384;  // 4096 steps: the logger's soak bound
  RunH5(const std::string& path, const config::Scenario& scenario, const std::vector<TableSpec>& tables,
        std::uint64_t reopen_rows = kReopenRows);
  ~RunH5();  // closes without a flush or a status (a writer that never reached close() leaves "running")
  RunH5(const RunH5&) = delete;
  RunH5& operator=(const RunH5&) = delete;

  // Buffers one row of `table` (values: the columns after step and t).
  void append(std::size_t table, std::int64_t step, double t, const double* values, std::size_t count);
  // Writes the buffered rows and flushes the file: a reader sees every row appended so far.
  // HDF5's errors are thrown as WriteError (naming the call, the file and HDF5's reason).
  void flush();
  // Drops the buffered rows (the CSVs could not take them: run.h5 must not hold more).
  void discard_pending();
  // Flushes and ends the SWMR session (the file reopened for its status): close()'s slow
  // part, which RunTables' writer thread runs while the CSVs are fsynced. Nothing can be
  // appended after it. On a failure the file is abandoned (see abandon()).
  void end_swmr();
  // Flushes, closes (end_swmr() if not done), and writes status and error into the root's
  // attributes.
  void close(const std::string& status, const std::string& error);
  // After a failed write of its own: closes and deletes the file. HDF5 may have written a
  // dataset's new extent without its data (rows of zeros or garbage), and the file cannot
  // be cut back to a row: no run.h5 is better than one that holds wrong numbers. Returns
  // what became of it, for the error: " (run.h5 removed)" or why it could not be.
  std::string abandon() noexcept;

 private:
  struct Table {
    std::string name;
    std::vector<std::int64_t> datasets;     // hid_t, one per column
    std::vector<std::string> columns;       // their names
    std::vector<std::int64_t> steps;        // buffered rows
    std::vector<std::vector<double>> values;  // t and the values, column by column
    std::uint64_t written = 0;              // rows in the file
  };
  void close_ids() noexcept;

  std::string path_;
  std::int64_t file_ = -1;  // hid_t (hdf5.h stays out of this header)
  bool swmr_ = true;        // file_ is open for SWMR writing (until end_swmr())
  std::uint64_t reopen_rows_;
  std::vector<Table> tables_;
  std::uint64_t rows_at_open_ = 0;  // rows of all tables when the file was last opened

  std::uint64_t table_rows() const;
  void close_file();  // every dataset, then the file; throws naming the call
  void reopen();
};

}  // namespace gyrocosim::output
