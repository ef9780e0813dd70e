#include "gyrocosim/output/run_h5.hpp"

#include <hdf5.h>

#include <malloc.h>

#include <cerrno>
#include <cstring>
#include <unistd.h>

#include <mutex>
#include <stdexcept>
#include <type_traits>

#include "gyrocosim/output/run_directory.hpp"

namespace gyrocosim::output {

namespace {
static_assert(std::is_same_v<hid_t, std::int64_t>, "run_h5.hpp keeps hid_t as std::int64_t");

// The file is flushed every 64 rows and whenever the logger waits, each time with a partial
// last chunk per column. Partial chunks are stored unfiltered (H5D_CHUNK_DONT_FILTER_PARTIAL_
// CHUNKS) and a chunk is compressed once, when full: compressing every partial chunk at every
// flush (zlib's set-up alone per chunk) took twice the CPU (the default flight flushed every
// 32 rows: 0.49 against 0.27 CPU-s; the CSVs alone 0.09). 1024 rows: 2.5 MB for that flight's
// 9001 rows (the CSVs: 3.4 MB; 64-row chunks, all compressed, 1.9 MB).
constexpr hsize_t kChunkRows = 1024;

// HDF5's innermost reason; a failed write's (several lines: time, descriptor, buffer...)
// cut to its first words and the system's message, "file write failed: No space left on device".
herr_t take_innermost(unsigned n, const H5E_error2_t* e, void* out) {
  if (n != 0) return 0;
  std::string desc = e->desc;
  const std::size_t message = desc.find("error message = '");
  if (message != std::string::npos) {
    const std::size_t from = message + 17, to = desc.find('\'', from);
    desc = desc.substr(0, desc.find(':')) + ": " + desc.substr(from, to == std::string::npos ? to : to - from);
  }
  *static_cast<std::string*>(out) = std::string(e->func_name) + ": " + desc;
  return 0;
}

// Every HDF5 call goes through here: a negative return is an error naming the call and
// the file, with HDF5's own innermost reason (its automatic stack print is off).
template <class T>
T check(T result, const std::string& call, const std::string& path) {
  if (result >= 0) return result;
  std::string reason;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, take_innermost, &reason);
  H5Eclear2(H5E_DEFAULT);
  throw WriteError(path + ": " + call + " failed" + (reason.empty() ? "" : " (" + reason + ")"));
}

// Closes a temporary HDF5 object at the end of its scope.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() { close(id); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
};

// Writes a UTF-8 string attribute (h5py reads it as str), replacing one of that name.
void set_string(hid_t object, const char* name, const std::string& value, const std::string& path) {
  const std::string what = std::string("(") + name + ")";
  if (check(H5Aexists(object, name), "H5Aexists" + what, path) > 0) {
    check(H5Adelete(object, name), "H5Adelete" + what, path);
  }
  const Handle type{check(H5Tcopy(H5T_C_S1), "H5Tcopy" + what, path), H5Tclose};
  check(H5Tset_size(type.id, H5T_VARIABLE), "H5Tset_size" + what, path);
  check(H5Tset_cset(type.id, H5T_CSET_UTF8), "H5Tset_cset" + what, path);
  const Handle space{check(H5Screate(H5S_SCALAR), "H5Screate" + what, path), H5Sclose};
  const Handle attr{check(H5Acreate2(object, name, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), "H5Acreate2" + what, path),
                    H5Aclose};
  const char* text = value.c_str();
  check(H5Awrite(attr.id, type.id, &text), "H5Awrite" + what, path);
}

void set_int64(hid_t object, const char* name, std::int64_t value, const std::string& path) {
  const std::string what = std::string("(") + name + ")";
  const Handle space{check(H5Screate(H5S_SCALAR), "H5Screate" + what, path), H5Sclose};
  const Handle attr{check(H5Acreate2(object, name, H5T_STD_I64LE, space.id, H5P_DEFAULT, H5P_DEFAULT), "H5Acreate2" + what, path),
                    H5Aclose};
  check(H5Awrite(attr.id, H5T_NATIVE_INT64, &value), "H5Awrite" + what, path);
}

// The SWMR file format: the 1.10 library's latest.
hid_t file_access(const std::string& path) {
  const hid_t fapl = check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate(file access)", path);
  if (H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST) < 0) {
    H5Pclose(fapl);
    check(-1, "H5Pset_libver_bounds", path);
  }
  return fapl;
}

// A chunk cache of one chunk, the one being filled (the default, 1 MB per dataset, keeps
// chunks already written).
hid_t dataset_access(const std::string& what, const std::string& path) {
  const hid_t dapl = check(H5Pcreate(H5P_DATASET_ACCESS), "H5Pcreate" + what, path);
  if (H5Pset_chunk_cache(dapl, 521, kChunkRows * sizeof(double), 1.0) < 0) {
    H5Pclose(dapl);
    check(-1, "H5Pset_chunk_cache" + what, path);
  }
  return dapl;
}

hid_t create_column(hid_t group, const std::string& table, const Column& column, bool is_step, const std::string& path) {
  const std::string what = "(" + table + "/" + column.name + ")";
  const hsize_t empty = 0, unlimited = H5S_UNLIMITED;
  const Handle space{check(H5Screate_simple(1, &empty, &unlimited), "H5Screate_simple" + what, path), H5Sclose};
  const Handle dcpl{check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate" + what, path), H5Pclose};
  check(H5Pset_chunk(dcpl.id, 1, &kChunkRows), "H5Pset_chunk" + what, path);
  check(H5Pset_chunk_opts(dcpl.id, H5D_CHUNK_DONT_FILTER_PARTIAL_CHUNKS), "H5Pset_chunk_opts" + what, path);
  check(H5Pset_shuffle(dcpl.id), "H5Pset_shuffle" + what, path);
  check(H5Pset_deflate(dcpl.id, 1), "H5Pset_deflate" + what, path);
  const Handle dapl{dataset_access(what, path), H5Pclose};
  const hid_t type = is_step ? H5T_STD_I64LE : H5T_IEEE_F64LE;
  const hid_t dataset = check(H5Dcreate2(group, column.name, type, space.id, H5P_DEFAULT, dcpl.id, dapl.id),
                              "H5Dcreate2" + what, path);
  try {
    set_string(dataset, "units", column.units, path);
  } catch (...) {
    H5Dclose(dataset);
    throw;
  }
  return dataset;
}

// HDF5's automatic error print is per thread (Debian's build is thread-safe), and RunTables
// may create, flush and close the file on different threads: every entry point turns it off.
void quiet_this_thread() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

void write_column(hid_t dataset, hsize_t from, hsize_t count, hid_t memory_type, const void* data, const std::string& what,
                  const std::string& path) {
  const hsize_t size = from + count;
  check(H5Dset_extent(dataset, &size), "H5Dset_extent" + what, path);
  const Handle file_space{check(H5Dget_space(dataset), "H5Dget_space" + what, path), H5Sclose};
  check(H5Sselect_hyperslab(file_space.id, H5S_SELECT_SET, &from, nullptr, &count, nullptr), "H5Sselect_hyperslab" + what,
        path);
  const Handle memory_space{check(H5Screate_simple(1, &count, nullptr), "H5Screate_simple" + what, path), H5Sclose};
  check(H5Dwrite(dataset, memory_type, memory_space.id, file_space.id, H5P_DEFAULT, data), "H5Dwrite" + what, path);
}
}  // namespace

RunH5::RunH5(const std::string& path, const config::Scenario& scenario, const std::vector<TableSpec>& tables,
             std::uint64_t reopen_rows)
    : path_(path), reopen_rows_(reopen_rows) {
  static std::once_flag quiet;
  std::call_once(quiet, [] {
    // HDF5 1.10 keeps a file whose H5Fclose failed (a full disk) and crashes closing it
    // again in its exit handler (H5F__close_cb): no exit handler; every file is closed here.
    H5dont_atexit();
    // zlib allocates and frees ~256 KB per chunk compressed; with glibc's default 128 KB trim
    // threshold each free gave the heap's top back to the kernel (brk, TLB flushes, page faults
    // on the next memset): the default flight took 8 s instead of 0.44 s.
    mallopt(M_TRIM_THRESHOLD, 1 << 20);
    // That setting also fixes glibc's mmap threshold at 128 KB: each file open (reopen()'s
    // metadata cache, ~300 KB, calloc'ed) and HDF5's larger buffers were mmapped, faulted in
    // page by page and unmapped again (15% of the writer's time on the default flight).
    mallopt(M_MMAP_THRESHOLD, 16 << 20);
  });
  quiet_this_thread();
  try {
    {
      const Handle fapl{file_access(path), H5Pclose};
      file_ = check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id), "H5Fcreate", path);
    }
    set_string(file_, "scenario_name", scenario.name, path);
    set_string(file_, "configuration", config::resolved_json(scenario), path);
    set_string(file_, "scenario", scenario.yaml_text, path);
    set_string(file_, "program_version", program_version(), path);
    set_string(file_, "status", "running", path);
    set_string(file_, "error", "", path);
    set_int64(file_, "dt_ns", scenario.cosim.dt_ns, path);
    for (const TableSpec& spec : tables) {
      Table& table = tables_.emplace_back();
      table.name = spec.name;
      table.values.resize(spec.columns.size() - 1);
      const std::string group_what = std::string("(") + spec.name + ")";
      const Handle group{check(H5Gcreate2(file_, spec.name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate2" + group_what, path),
                         H5Gclose};
      for (std::size_t c = 0; c < spec.columns.size(); ++c) {
        table.datasets.push_back(create_column(group.id, spec.name, spec.columns[c], c == 0, path));
        table.columns.emplace_back(spec.columns[c].name);
      }
    }
    // Every object exists: from here on only the datasets grow, which SWMR allows.
    check(H5Fstart_swmr_write(file_), "H5Fstart_swmr_write", path);
  } catch (const WriteError& e) {
    throw WriteError(e.what() + abandon());
  }
}

std::string RunH5::abandon() noexcept {
  close_ids();
  if (::unlink(path_.c_str()) == 0 || errno == ENOENT) return " (run.h5 removed)";
  return std::string(" (run.h5 could not be removed: ") + std::strerror(errno) + "; its rows may be wrong)";
}

RunH5::~RunH5() { close_ids(); }  // without a flush: RunTables decides what reaches the file

void RunH5::close_ids() noexcept {
  quiet_this_thread();
  for (Table& table : tables_) {
    for (hid_t dataset : table.datasets) H5Dclose(dataset);
    table.datasets.clear();
  }
  if (file_ >= 0) H5Fclose(file_);
  file_ = -1;
}

void RunH5::append(std::size_t table, std::int64_t step, double t, const double* values, std::size_t count) {
  if (file_ < 0) throw std::logic_error(path_ + ": write after close");
  Table& tab = tables_.at(table);
  if (count + 1 != tab.values.size()) throw std::logic_error(path_ + ": wrong number of columns");
  tab.steps.push_back(step);
  tab.values[0].push_back(t);
  for (std::size_t i = 0; i < count; ++i) tab.values[i + 1].push_back(values[i]);
}

void RunH5::discard_pending() {
  for (Table& table : tables_) {
    table.steps.clear();
    for (auto& column : table.values) column.clear();
  }
}

void RunH5::flush() {
  if (file_ < 0) return;  // closed: nothing buffered (the logger's idle hook may still call it)
  quiet_this_thread();
  bool pending = false;
  for (const Table& table : tables_) pending = pending || !table.steps.empty();
  if (!pending) return;  // the logger's idle hook calls this whenever it waits
  for (Table& table : tables_) {
    const hsize_t count = table.steps.size();
    if (count == 0) continue;
    const std::string what = "(" + table.name + ")";
    write_column(table.datasets[0], table.written, count, H5T_NATIVE_INT64, table.steps.data(), what, path_);
    for (std::size_t c = 0; c < table.values.size(); ++c) {
      write_column(table.datasets[c + 1], table.written, count, H5T_NATIVE_DOUBLE, table.values[c].data(), what, path_);
      table.values[c].clear();
    }
    table.steps.clear();
    table.written += count;
  }
  check(H5Fflush(file_, H5F_SCOPE_LOCAL), "H5Fflush", path_);
  if (table_rows() - rows_at_open_ >= reopen_rows_) reopen();
}

void RunH5::close_file() {
  for (Table& table : tables_) {
    for (hid_t dataset : table.datasets) check(H5Dclose(dataset), "H5Dclose", path_);
    table.datasets.clear();
  }
  const hid_t file = file_;
  file_ = -1;
  check(H5Fclose(file), "H5Fclose", path_);
}

std::uint64_t RunH5::table_rows() const {
  std::uint64_t rows = 0;
  for (const Table& table : tables_) rows += table.written;
  return rows;
}

// HDF5 1.10 keeps the metadata of a file written in SWMR mode in its cache until the file is
// closed (its flush dependencies pin it): memory grew by about 180 bytes per row (soak.one_hour:
// the logger +5.9 MB in 36,000 steps). Closing and opening the file again for SWMR writing
// every reopen_rows rows bounds it; readers keep reading across it.
void RunH5::reopen() {
  close_file();
  const Handle fapl{file_access(path_), H5Pclose};
  file_ = check(H5Fopen(path_.c_str(), H5F_ACC_RDWR | H5F_ACC_SWMR_WRITE, fapl.id), "H5Fopen(SWMR write)", path_);
  for (Table& table : tables_) {
    for (const std::string& column : table.columns) {
      const std::string name = "/" + table.name + "/" + column;
      const Handle dapl{dataset_access("(" + name + ")", path_), H5Pclose};
      table.datasets.push_back(check(H5Dopen2(file_, name.c_str(), dapl.id), "H5Dopen2(" + name + ")", path_));
    }
  }
  rows_at_open_ = table_rows();
}

void RunH5::end_swmr() {
  if (file_ < 0 || !swmr_) return;
  quiet_this_thread();
  try {
    flush();
    close_file();
    // SWMR allows no new attribute: the status goes in after the SWMR session, on the closed
    // file. A failure here too leaves the file marked open (h5clear would be needed): abandoned.
    const Handle fapl{file_access(path_), H5Pclose};
    file_ = check(H5Fopen(path_.c_str(), H5F_ACC_RDWR, fapl.id), "H5Fopen", path_);
    swmr_ = false;
  } catch (const WriteError& e) {
    throw WriteError(e.what() + abandon());
  }
}

void RunH5::close(const std::string& status, const std::string& error) {
  if (file_ < 0) return;
  quiet_this_thread();
  end_swmr();
  try {
    set_string(file_, "status", status, path_);
    set_string(file_, "error", error, path_);
    const hid_t file = file_;
    file_ = -1;
    check(H5Fclose(file), "H5Fclose", path_);
  } catch (const WriteError& e) {
    throw WriteError(e.what() + abandon());
  }
}

}  // namespace gyrocosim::output
