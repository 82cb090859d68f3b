// RunOutput: the run file STEM.h5 (HDF5 in SWMR mode), its XDMF index STEM.xdmf for ParaView and
// the time series again as STEM_timeseries.csv. Schema, units and how to read it: docs/output.md.
//
// Why the writes are ordered the way they are:
//  - HDF5's SWMR mode forbids creating objects or attributes once it is on, so the constructor
//    creates every group, dataset and attribute up front and only then starts SWMR writing;
//    afterwards the file only grows by H5Dset_extent.
//  - Time-series rows are buffered in memory and written in batches (on every snapshot, on
//    flush(), on close, and whenever kRowBatch rows have piled up): a row per step written
//    straight to HDF5 would cost one H5Dset_extent + H5Dwrite per column per step.
//  - A snapshot is written and flushed before the XDMF file names it, so ParaView never sees a
//    grid whose data is not in the file yet; the XDMF file is replaced by rename, never edited.
#include "io/run_output.hpp"

#include <hdf5.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

#include "io/hdf5_util.hpp"

#ifndef REGOLITH_VERSION
// The build is expected to define this from the CMake project version.
#define REGOLITH_VERSION "unknown"
#endif

namespace regolith {
namespace {

using hdf5::hdf5_error_text;
using hdf5::Hid;
using hdf5::QuietHdf5Errors;
using hdf5::string_type;

// Vector fields (position, velocity, spin) are written straight from std::vector<Vec3>: that
// needs three packed doubles per element, no padding.
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

// Rows buffered before they are written to HDF5 even without a snapshot or flush().
constexpr std::size_t kRowBatch = 4096;
// Rows per chunk of a time-series dataset: 32 KiB per scalar column.
constexpr hsize_t kRowsPerChunk = 4096;
// CSV text buffered before it is written out between flushes.
constexpr std::size_t kCsvBatchBytes = 1 << 20;
// gzip level of the snapshot datasets; 0 = off. Off by default because compression costs more
// time than the run can spare at every snapshot, and positions of settled grains compress badly.
// Not yet exposed through RunOutput's constructor (docs/output.md).
constexpr int kSnapshotGzipLevel = 0;

constexpr const char* kUnitsNote =
    "SI units throughout (m, s, kg, N, J, rad); every dataset has a 'unit' attribute; "
    "'1' marks a dimensionless number, count or index, '' marks text";

// ---- HDF5 plumbing --------------------------------------------------------------------------

std::string format_double(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exact
  return std::string(buf, r.ptr);
}

// A CSV value: a count as an integer, else as format_double.
std::string format_value(double v, NumberType t) {
  return t == NumberType::kInt64 ? std::to_string(std::llround(v)) : format_double(v);
}

// RFC 4180 quoting, needed only if a column name or unit holds a comma, quote or newline.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

hid_t stored_type(NumberType t) {
  switch (t) {
    case NumberType::kInt64:
      return H5T_STD_I64LE;
    case NumberType::kUInt16:
      return H5T_STD_U16LE;
    case NumberType::kInt32:
      return H5T_STD_I32LE;
    case NumberType::kFloat64:
      break;
  }
  return H5T_IEEE_F64LE;
}

hid_t native_type(NumberType t) {
  switch (t) {
    case NumberType::kInt64:
      return H5T_NATIVE_INT64;
    case NumberType::kUInt16:
      return H5T_NATIVE_UINT16;
    case NumberType::kInt32:
      return H5T_NATIVE_INT32;
    case NumberType::kFloat64:
      break;
  }
  return H5T_NATIVE_DOUBLE;
}

// Bytes of one number of a type.
std::size_t number_bytes(NumberType t) {
  return t == NumberType::kUInt16 ? 2 : t == NumberType::kInt32 ? 4 : 8;
}

// XDMF's NumberType and Precision (bytes) of a stored type.
std::pair<const char*, const char*> xdmf_type(NumberType t) {
  switch (t) {
    case NumberType::kInt64:
      return {"Int", "8"};
    case NumberType::kUInt16:
      return {"UInt", "2"};
    case NumberType::kInt32:
      return {"Int", "4"};
    case NumberType::kFloat64:
      break;
  }
  return {"Float", "8"};
}

// Grain fields become /grains/NAME or /snapshots/NAME: plain names, once each, and the sampled
// `position` the XDMF geometry needs.
void validate_fields(const std::vector<GrainField>& fields) {
  std::set<std::string> names;
  bool geometry = false;
  for (const GrainField& f : fields) {
    auto bad = [&](const std::string& why) {
      throw std::invalid_argument("RunOutput: grain field '" + f.name + "': " + why);
    };
    if (f.width != 1 && f.width != 3) bad("width must be 1 or 3, got " + std::to_string(f.width));
    if (f.name.empty() || f.name.find_first_of("/:") != std::string::npos || f.name == "." ||
        f.name == "..")
      bad("a field name must be non-empty and hold no '/' or ':'");
    if (f.every_snapshot && (f.name == "time" || f.name == "step" || f.name == "mesh_vertices"))
      bad("name reserved in /snapshots");
    if (f.view == nullptr) bad("no values");
    if (!names.insert(f.name).second) bad("duplicate name");
    if (f.name == "position") {
      if (!f.every_snapshot || f.width != 3 || f.type != NumberType::kFloat64)
        bad("the grains' geometry must be sampled with every snapshot, 3 float64 a grain");
      geometry = true;
    }
  }
  if (!geometry)
    throw std::invalid_argument("RunOutput: no grain field 'position' (the XDMF geometry)");
}

// Column names become HDF5 paths below /timeseries ("wall_force/floor" -> group wall_force,
// dataset floor); reject what cannot be one or would clash with another column.
void validate_columns(const std::vector<TimeSeriesColumn>& columns) {
  std::set<std::string> names;
  for (const auto& c : columns) {
    const std::string& n = c.name;
    auto bad = [&](const std::string& why) {
      throw std::invalid_argument("RunOutput: time-series column '" + n + "': " + why);
    };
    if (c.width != 1 && c.width != 3 && c.width != 4)
      bad("width must be 1, 3 or 4, got " + std::to_string(c.width));
    if (n.empty()) bad("empty name");
    if (n.front() == '/' || n.back() == '/' || n.find("//") != std::string::npos)
      bad("empty path component");
    std::size_t start = 0;
    while (start <= n.size()) {
      const std::size_t end = std::min(n.find('/', start), n.size());
      const std::string part = n.substr(start, end - start);
      if (part == "." || part == "..") bad("path component '" + part + "'");
      start = end + 1;
    }
    if (n == "time" || n == "step") bad("name reserved for the time and step columns");
    if (!names.insert(n).second) bad("duplicate name");
  }
  // "a" and "a/b" cannot both exist: "a" would have to be a dataset and a group.
  for (const auto& a : names)
    for (const auto& b : names)
      if (b.size() > a.size() && b.compare(0, a.size(), a) == 0 && b[a.size()] == '/')
        throw std::invalid_argument("RunOutput: time-series column '" + a +
                                    "' clashes with column '" + b + "' (a name is a prefix group)");
}

// The CSV file's first line: "time [s],step", then each column with its unit, a vector's as
// NAME_x, NAME_y, NAME_z, a quaternion's as NAME_w, NAME_x, ...
std::string csv_header(const std::vector<TimeSeriesColumn>& columns) {
  std::string header = "time [s],step";
  for (const auto& c : columns) {
    if (c.width == 1) {
      header += "," + csv_field(c.name + " [" + c.unit + "]");
    } else if (c.width == 3) {
      for (const char* axis : {"_x", "_y", "_z"})
        header += "," + csv_field(c.name + axis + " [" + c.unit + "]");
    } else {
      for (const char* part : {"_w", "_x", "_y", "_z"})
        header += "," + csv_field(c.name + part + " [" + c.unit + "]");
    }
  }
  return header;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

struct RunOutput::Impl : hdf5::CheckedWriter {
  std::filesystem::path h5_path, xdmf_path, csv_path;
  std::string h5_name;  // file name only: the XDMF file refers to it relative to itself
  std::vector<TimeSeriesColumn> columns;
  std::size_t row_width = 0;  // numbers per row, vectors counted as 3
  hsize_t n_grains = 0;
  std::vector<GrainField> fields;

  Hid file;
  Hid snap_time, snap_step;
  std::vector<Hid> snap_fields;  // same order as `fields`; empty for the constant ones
  std::vector<OutputMesh> meshes;
  std::vector<Hid> snap_mesh_vertices;  // (snapshot, vertex, xyz) per mesh
  bool contacts_on = false;
  bool continued = false;  // an existing file opened again (a restart), not a new one
  hsize_t contact_rows = 0;
  Hid c_time, c_step, c_body, c_grain, c_point, c_normal, c_force, c_overlap;
  Hid ts_time, ts_step;
  std::vector<Hid> ts_columns;  // same order as `columns`

  // A sensor's samples: /sensors/NAME and NAME_imu.csv, rows buffered as the time series'.
  struct Stream {
    SensorStream spec;
    std::size_t width = 0;  // numbers per row
    Hid time, step;
    std::vector<Hid> columns;
    hsize_t rows_in_file = 0;
    std::vector<double> pending_time;
    std::vector<std::int64_t> pending_step;
    std::vector<std::vector<double>> pending_values;
    std::filesystem::path csv_path;
    std::FILE* csv = nullptr;
    std::string csv_pending;
  };
  std::vector<Stream> streams;

  // Rows in ascending grain id: row k of /grains/* and of every snapshot is the same grain,
  // whatever slot the simulation keeps it in (it re-sorts its grains now and then).
  std::vector<std::int64_t> row_id;     // (N) the grains' ids, ascending
  std::vector<std::uint32_t> row_slot;  // (N) the slot of each row in the grains last given
  std::vector<std::int64_t> slot_id;    // (N) those grains' ids by slot, to notice a re-sort
  bool rows_are_slots = true;           // row_slot is the identity
  std::vector<unsigned char> gathered;  // one field's values in row order

  // row_slot for these grains; on the first call, row_id. Throws std::invalid_argument if two
  // grains share an id, or if the grains are not those of the first call.
  void order_rows(const Particles& g) {
    if (!row_id.empty() && g.id == slot_id) return;  // same slots as last time
    if (g.id.size() != n_grains)
      throw std::invalid_argument("RunOutput: " + std::to_string(g.id.size()) +
                                  " grain ids, the run file holds " + std::to_string(n_grains));
    slot_id = g.id;
    row_slot.resize(g.id.size());
    for (std::size_t k = 0; k < row_slot.size(); ++k) row_slot[k] = std::uint32_t(k);
    const std::int64_t* id = g.id.data();
    std::stable_sort(row_slot.begin(), row_slot.end(),
                     [id](std::uint32_t a, std::uint32_t b) { return id[a] < id[b]; });
    const bool first = row_id.empty();
    if (first) row_id.resize(row_slot.size());
    rows_are_slots = true;
    for (std::size_t k = 0; k < row_slot.size(); ++k) {
      const std::int64_t i = id[row_slot[k]];
      if (k > 0 && i == id[row_slot[k - 1]])
        throw std::invalid_argument("RunOutput: two grains have the id " + std::to_string(i));
      if (first) row_id[k] = i;
      if (i != row_id[k])
        throw std::invalid_argument("RunOutput: grain id " + std::to_string(i) +
                                    " is not among the run file's grains");
      rows_are_slots = rows_are_slots && row_slot[k] == k;
    }
  }

  // A field's values in row order: `v` itself while rows are slots, else gathered.
  const void* in_rows(const GrainField& f, const FieldView& v) {
    if (rows_are_slots) return v.data;
    const std::size_t bytes = std::size_t(f.width) * number_bytes(f.type);
    gathered.resize(row_slot.size() * bytes);
    const unsigned char* from = static_cast<const unsigned char*>(v.data);
    for (std::size_t k = 0; k < row_slot.size(); ++k)
      std::copy_n(from + std::size_t(row_slot[k]) * bytes, bytes, gathered.data() + k * bytes);
    return gathered.data();
  }

  std::vector<double> snapshot_times;        // s, one per snapshot written, for the XDMF file
  std::vector<std::int64_t> snapshot_steps;  // their steps
  hsize_t rows_in_file = 0;                  // time-series rows already in HDF5
  std::int64_t last_row_step = -1;           // step of the last row given (in HDF5 or pending)

  // Rows not yet in HDF5; per-column data as row-major (rows, width).
  std::vector<double> pending_time;
  std::vector<std::int64_t> pending_step;
  std::vector<std::vector<double>> pending_values;

  std::FILE* csv = nullptr;
  std::string csv_pending;  // whole rows only, so a crash cannot leave half a row in the file

  ~Impl() {
    if (csv != nullptr) std::fclose(csv);
    for (Stream& st : streams)
      if (st.csv != nullptr) std::fclose(st.csv);
  }

  void describe(hid_t obj, const std::string& unit, const std::string& description) const {
    write_string_attribute(obj, "unit", unit);
    write_string_attribute(obj, "description", description);
  }

  // A list of names as a (count) dataset of fixed-length strings, written once.
  void write_names(hid_t loc, const char* name, const std::vector<std::string>& names,
                   const std::string& description) const {
    std::size_t longest = 1;
    for (const auto& m : names) longest = std::max(longest, m.size());
    std::string buf(names.size() * longest, '\0');
    for (std::size_t i = 0; i < names.size(); ++i)
      buf.replace(i * longest, names[i].size(), names[i]);
    Hid type = string_type(longest);
    const hsize_t dims[1] = {names.size()};
    write_fixed(loc, name, type, type, 1, dims, buf.data(), "", description);
  }

  // A fixed-size dataset written once, at creation.
  Hid write_fixed(hid_t loc, const char* name, hid_t file_type, hid_t mem_type, int rank,
                  const hsize_t* dims, const void* data, const std::string& unit,
                  const std::string& description) const {
    Hid space = checked(H5Screate_simple(rank, dims, nullptr), H5Sclose, "create dataspace");
    Hid dset =
        checked(H5Dcreate2(loc, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                H5Dclose, std::string("create dataset ") + name);
    hsize_t count = 1;
    for (int i = 0; i < rank; ++i) count *= dims[i];
    if (count > 0)
      check(H5Dwrite(dset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
            std::string("write dataset ") + name);
    describe(dset, unit, description);
    return dset;
  }

  // An empty dataset extensible along its first axis; the other axes are `tail` (rank-1 of
  // them). `chunk_rows` rows per chunk.
  Hid create_extensible(hid_t loc, const std::string& name, hid_t file_type, int rank,
                        const hsize_t* tail, hsize_t chunk_rows, int gzip_level, hid_t lcpl,
                        const std::string& unit, const std::string& description) const {
    hsize_t dims[3] = {0, 0, 0}, maxdims[3] = {H5S_UNLIMITED, 0, 0}, chunk[3] = {chunk_rows, 0, 0};
    for (int i = 1; i < rank; ++i) {
      dims[i] = tail[i - 1];
      // A chunk must be at least one element along each axis and no larger than a fixed axis,
      // so an axis of length 0 (no grains) is given room for one.
      maxdims[i] = std::max<hsize_t>(tail[i - 1], 1);
      chunk[i] = maxdims[i];
    }
    Hid space = checked(H5Screate_simple(rank, dims, maxdims), H5Sclose, "create dataspace");
    Hid dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create property list");
    check(H5Pset_chunk(dcpl, rank, chunk), "set chunk size of " + name);
    if (gzip_level > 0) {
      check(H5Pset_shuffle(dcpl), "set shuffle filter of " + name);
      check(H5Pset_deflate(dcpl, unsigned(gzip_level)), "set gzip filter of " + name);
    }
    Hid dset = checked(H5Dcreate2(loc, name.c_str(), file_type, space, lcpl, dcpl, H5P_DEFAULT),
                       H5Dclose, "create dataset " + name);
    describe(dset, unit, description);
    return dset;
  }

  // Grows `dset` along its first axis from `old_rows` to old_rows + rows and writes `data`
  // (rows x tail, row-major) into the new part.
  void append(hid_t dset, int rank, hsize_t old_rows, hsize_t rows, hid_t mem_type,
              const void* data, const char* what) const {
    hsize_t dims[3] = {old_rows + rows, 0, 0}, start[3] = {old_rows, 0, 0}, count[3] = {rows, 0, 0};
    {
      Hid space = checked(H5Dget_space(dset), H5Sclose, std::string("get dataspace of ") + what);
      hsize_t cur[3];
      H5Sget_simple_extent_dims(space, cur, nullptr);
      for (int i = 1; i < rank; ++i) dims[i] = count[i] = cur[i];
    }
    check(H5Dset_extent(dset, dims), std::string("extend ") + what);
    hsize_t total = rows;
    for (int i = 1; i < rank; ++i) total *= count[i];
    if (total == 0) return;
    Hid file_space = checked(H5Dget_space(dset), H5Sclose, std::string("get dataspace of ") + what);
    check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr),
          std::string("select rows of ") + what);
    Hid mem_space = checked(H5Screate_simple(rank, count, nullptr), H5Sclose, "create dataspace");
    check(H5Dwrite(dset, mem_type, mem_space, file_space, H5P_DEFAULT, data),
          std::string("write ") + what);
  }

  void write_pending_rows() {
    const hsize_t rows = pending_time.size();
    if (rows == 0) return;
    // Columns before time, so a SWMR reader that sizes the series by /timeseries/time finds every
    // column at least that long.
    for (std::size_t c = 0; c < columns.size(); ++c)
      append(ts_columns[c], columns[c].width == 1 ? 1 : 2, rows_in_file, rows, H5T_NATIVE_DOUBLE,
             pending_values[c].data(), columns[c].name.c_str());
    append(ts_step, 1, rows_in_file, rows, H5T_NATIVE_INT64, pending_step.data(),
           "/timeseries/step");
    append(ts_time, 1, rows_in_file, rows, H5T_NATIVE_DOUBLE, pending_time.data(),
           "/timeseries/time");
    rows_in_file += rows;
    pending_time.clear();
    pending_step.clear();
    for (auto& v : pending_values) v.clear();
  }

  // ---- continuing a run file (a restart) ----------------------------------------------------

  // Opens the extensible dataset PATH of an existing run file and checks that its axes after the
  // first are `tail` (rank-1 of them): the file must have been written for these grains, fields,
  // columns and meshes.
  Hid open_extensible(const std::string& path, int rank, const hsize_t* tail) const {
    auto refuse = [&](const std::string& why) -> Hid {
      throw std::invalid_argument(h5_path.string() + ": " + path + " " + why +
                                  ": the run file was written for other grains or other output");
    };
    if (!exists(path)) return refuse("is missing");
    Hid dset = checked(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, "open " + path);
    Hid space = checked(H5Dget_space(dset), H5Sclose, "get dataspace of " + path);
    hsize_t dims[3] = {0, 0, 0};
    if (H5Sget_simple_extent_ndims(space) != rank) return refuse("has another rank");
    H5Sget_simple_extent_dims(space, dims, nullptr);
    for (int i = 1; i < rank; ++i)
      if (dims[i] != tail[i - 1]) return refuse("has another shape");
    return dset;
  }

  // Whether the object at an absolute PATH exists (H5Lexists needs every group before it to).
  bool exists(const std::string& path) const {
    for (std::size_t end = path.find('/', 1);; end = path.find('/', end + 1)) {
      if (H5Lexists(file, path.substr(0, end).c_str(), H5P_DEFAULT) <= 0) return false;
      if (end == std::string::npos) return true;
    }
  }

  // Datasets in the group at PATH and its subgroups.
  hsize_t datasets_below(const char* path) const {
    hsize_t n = 0;
    Hid g = checked(H5Gopen2(file, path, H5P_DEFAULT), H5Gclose, std::string("open ") + path);
    check(H5Lvisit(
              g, H5_INDEX_NAME, H5_ITER_INC,
              [](hid_t loc, const char* name, const H5L_info_t*, void* count) -> herr_t {
                H5O_info_t info;
                if (H5Oget_info_by_name2(loc, name, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0)
                  return -1;
                if (info.type == H5O_TYPE_DATASET) ++*static_cast<hsize_t*>(count);
                return 0;
              },
              &n),
          std::string("list ") + path);
    return n;
  }

  hsize_t extent(hid_t dset) const {
    Hid space = checked(H5Dget_space(dset), H5Sclose, "get dataspace");
    hsize_t dims[3] = {0, 0, 0};
    H5Sget_simple_extent_dims(space, dims, nullptr);
    return dims[0];
  }

  // The first `rows` rows of a dataset of `width` numbers a row.
  template <class T>
  std::vector<T> read_rows(hid_t dset, hid_t mem_type, hsize_t rows, hsize_t width,
                           const std::string& what) const {
    std::vector<T> v(rows * width);
    if (rows == 0) return v;
    Hid file_space = checked(H5Dget_space(dset), H5Sclose, "get dataspace of " + what);
    const int rank = H5Sget_simple_extent_ndims(file_space);
    hsize_t start[3] = {0, 0, 0}, count[3] = {rows, width, 1};
    check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr),
          "select rows of " + what);
    Hid mem_space = checked(H5Screate_simple(rank, count, nullptr), H5Sclose, "create dataspace");
    check(H5Dread(dset, mem_type, mem_space, file_space, H5P_DEFAULT, v.data()), "read " + what);
    return v;
  }

  // Shrinks a dataset along its first axis to `rows`.
  void truncate(hid_t dset, hsize_t rows, const std::string& what) const {
    Hid space = checked(H5Dget_space(dset), H5Sclose, "get dataspace of " + what);
    hsize_t dims[3] = {0, 0, 0};
    H5Sget_simple_extent_dims(space, dims, nullptr);
    dims[0] = rows;
    check(H5Dset_extent(dset, dims), "truncate " + what);
  }

  // Of datasets whose rows are stamped by `step` (and that a crash may have left at different
  // lengths: the writer extends `time` last), how many leading rows to keep so that none lies
  // after step `last`: the rows every one of them holds, up to the first one after `last`.
  hsize_t rows_through(hid_t step_dset, const std::vector<hid_t>& all, std::int64_t last,
                       const std::string& what) const {
    hsize_t n = extent(step_dset);
    for (hid_t d : all) n = std::min(n, extent(d));
    const std::vector<std::int64_t> steps =
        read_rows<std::int64_t>(step_dset, H5T_NATIVE_INT64, n, 1, what);
    return hsize_t(std::upper_bound(steps.begin(), steps.end(), last) - steps.begin());
  }

  // Opens an existing run file to continue it after step `last`: drops its snapshots, rows and
  // contacts of later steps (a previous attempt's, which the restart computes again) and leaves
  // every dataset open for appending, as the constructor of a new file does.
  void reopen(std::int64_t last, const Particles& grains) {
    Hid fapl = checked(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create property list");
    check(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "set format");
    // A run that was killed leaves the file marked as open for SWMR writing, and HDF5 refuses to
    // open it for writing again. The file is consistent (SWMR orders its writes so), and this is
    // the file access property that `h5clear -s` sets to clear the mark (HDF5 1.10 tools/h5clear;
    // the library registers it in every file access list, so H5Pset finds it by name).
    hbool_t clear_status_flags = 1;
    check(H5Pset(fapl, "clear_status_flags", &clear_status_flags), "allow reopening");
    file = checked(H5Fopen(h5_path.c_str(), H5F_ACC_RDWR, fapl), H5Fclose,
                   "open the run file to continue it");
    order_rows(grains);
    {  // the same grains: /grains/id holds their ids in ascending order
      if (exists("/grains/id")) {
        Hid ids = checked(H5Dopen2(file, "grains/id", H5P_DEFAULT), H5Dclose, "open /grains/id");
        if (extent(ids) != n_grains ||
            read_rows<std::int64_t>(ids, H5T_NATIVE_INT64, n_grains, 1, "/grains/id") != row_id)
          throw std::invalid_argument(h5_path.string() +
                                      ": /grains/id holds other grains than the run's: the run "
                                      "file was written for other grains");
      }
    }
    snap_time = open_extensible("/snapshots/time", 1, nullptr);
    snap_step = open_extensible("/snapshots/step", 1, nullptr);
    std::vector<hid_t> snapshot_sets = {snap_time, snap_step}, contact_sets;
    for (const GrainField& f : fields) {
      snap_fields.emplace_back();
      if (!f.every_snapshot) continue;
      const hsize_t tail[2] = {n_grains, 3};
      snap_fields.back() = open_extensible("/snapshots/" + f.name, f.width == 3 ? 3 : 2, tail);
      snapshot_sets.push_back(snap_fields.back());
    }
    for (const OutputMesh& m : meshes) {
      const hsize_t tail[2] = {m.vertex_count, 3};
      snap_mesh_vertices.push_back(open_extensible("/snapshots/mesh_vertices/" + m.name, 3, tail));
      snapshot_sets.push_back(snap_mesh_vertices.back());
    }
    ts_time = open_extensible("/timeseries/time", 1, nullptr);
    ts_step = open_extensible("/timeseries/step", 1, nullptr);
    std::vector<hid_t> row_sets = {ts_time, ts_step};
    for (const TimeSeriesColumn& c : columns) {
      const hsize_t tail[1] = {hsize_t(c.width)};
      ts_columns.push_back(open_extensible("/timeseries/" + c.name, c.width == 1 ? 1 : 2, tail));
      row_sets.push_back(ts_columns.back());
    }
    if (const hsize_t n = datasets_below("/timeseries"); n != columns.size() + 2)
      throw std::invalid_argument(h5_path.string() + ": /timeseries holds " +
                                  std::to_string(n - 2) + " columns, the run records " +
                                  std::to_string(columns.size()) +
                                  ": the run file was written for other grains or other output");
    const bool file_has_contacts = exists("/contacts");
    if (file_has_contacts != contacts_on)
      throw std::invalid_argument(
          h5_path.string() + ": the run file " +
          (file_has_contacts ? "records" : "does not record") + " /contacts, the run " +
          (contacts_on ? "records them" : "does not") + " (output.body_contacts)");
    if (contacts_on) {
      const hsize_t three[1] = {3};
      c_time = open_extensible("/contacts/time", 1, nullptr);
      c_step = open_extensible("/contacts/step", 1, nullptr);
      c_body = open_extensible("/contacts/body", 1, nullptr);
      c_grain = open_extensible("/contacts/grain_id", 1, nullptr);
      c_point = open_extensible("/contacts/point", 2, three);
      c_normal = open_extensible("/contacts/normal", 2, three);
      c_force = open_extensible("/contacts/force", 2, three);
      c_overlap = open_extensible("/contacts/overlap", 1, nullptr);
      contact_sets = {c_time, c_step, c_body, c_grain, c_point, c_normal, c_force, c_overlap};
    }
    std::vector<std::vector<hid_t>> stream_sets;
    for (Stream& st : streams) {
      const std::string at = "/sensors/" + st.spec.name + "/";
      if (!exists("/sensors/" + st.spec.name))
        throw std::invalid_argument(h5_path.string() + ": the run file has no " + at +
                                    " for sensor '" + st.spec.name + "'");
      st.time = open_extensible(at + "time", 1, nullptr);
      st.step = open_extensible(at + "step", 1, nullptr);
      stream_sets.push_back({st.time, st.step});
      for (const TimeSeriesColumn& c : st.spec.columns) {
        const hsize_t tail[1] = {hsize_t(c.width)};
        st.columns.push_back(open_extensible(at + c.name, c.width == 1 ? 1 : 2, tail));
        stream_sets.back().push_back(st.columns.back());
      }
    }
    // Every dataset is there and fits: only now is the file changed.
    const hsize_t snapshots = rows_through(snap_step, snapshot_sets, last, "/snapshots/step");
    for (hid_t d : snapshot_sets) truncate(d, snapshots, "/snapshots");
    snapshot_times = read_rows<double>(snap_time, H5T_NATIVE_DOUBLE, snapshots, 1, "time");
    snapshot_steps = read_rows<std::int64_t>(snap_step, H5T_NATIVE_INT64, snapshots, 1, "step");

    rows_in_file = rows_through(ts_step, row_sets, last, "/timeseries/step");
    for (hid_t d : row_sets) truncate(d, rows_in_file, "/timeseries");
    if (rows_in_file > 0)
      last_row_step =
          read_rows<std::int64_t>(ts_step, H5T_NATIVE_INT64, rows_in_file, 1, "/timeseries/step")
              .back();

    if (contacts_on) {
      contact_rows = rows_through(c_step, contact_sets, last, "/contacts/step");
      for (hid_t d : contact_sets) truncate(d, contact_rows, "/contacts");
    }
    for (std::size_t m = 0; m < streams.size(); ++m) {
      Stream& st = streams[m];
      const std::string at = "/sensors/" + st.spec.name;
      st.rows_in_file = rows_through(st.step, stream_sets[m], last, at + "/step");
      for (hid_t d : stream_sets[m]) truncate(d, st.rows_in_file, at);
    }
    check(H5Fflush(file, H5F_SCOPE_LOCAL), "flush");
  }

  // A CSV file again, from the `rows` kept in HDF5 (after reopen()) of a time, a step and
  // `columns` datasets (what = their HDF5 group), through a temporary file; returns the file
  // opened for appending. Serves the time series and each sensor's samples.
  std::FILE* rewrite_csv(const std::filesystem::path& path, hid_t time, hid_t step,
                         const std::vector<Hid>& dsets, const std::vector<TimeSeriesColumn>& cols,
                         hsize_t rows, const std::string& what) const {
    std::string text = csv_header(cols) + "\n";
    const std::vector<double> t =
        read_rows<double>(time, H5T_NATIVE_DOUBLE, rows, 1, what + "/time");
    const std::vector<std::int64_t> st =
        read_rows<std::int64_t>(step, H5T_NATIVE_INT64, rows, 1, what + "/step");
    std::vector<std::vector<double>> values;
    for (std::size_t c = 0; c < cols.size(); ++c)
      values.push_back(read_rows<double>(dsets[c], H5T_NATIVE_DOUBLE, rows, hsize_t(cols[c].width),
                                         what + "/" + cols[c].name));
    for (hsize_t r = 0; r < rows; ++r) {
      text += format_double(t[r]) + "," + std::to_string(st[r]);
      for (std::size_t c = 0; c < cols.size(); ++c)
        for (int j = 0; j < cols[c].width; ++j) {
          text += ",";
          text += format_value(values[c][r * std::size_t(cols[c].width) + std::size_t(j)],
                               cols[c].type);
        }
      text += '\n';
    }
    const std::filesystem::path tmp = path.string() + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) throw std::runtime_error(tmp.string() + ": cannot open for writing");
    const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) != 0 || !written) throw std::runtime_error(tmp.string() + ": write failed");
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw std::runtime_error(path.string() + ": rename failed: " + ec.message());
    std::FILE* appending = std::fopen(path.c_str(), "ab");
    if (appending == nullptr) throw std::runtime_error(path.string() + ": cannot open for writing");
    return appending;
  }

  void write_csv_pending() {
    if (!csv_pending.empty()) {
      const std::size_t n = std::fwrite(csv_pending.data(), 1, csv_pending.size(), csv);
      if (n != csv_pending.size()) throw std::runtime_error(csv_path.string() + ": write failed");
      csv_pending.clear();
    }
    if (std::fflush(csv) != 0) throw std::runtime_error(csv_path.string() + ": write failed");
  }

  void write_stream_rows(Stream& st) {
    const hsize_t rows = st.pending_time.size();
    if (rows == 0) return;
    const std::string at = "/sensors/" + st.spec.name + "/";
    for (std::size_t c = 0; c < st.spec.columns.size(); ++c)
      append(st.columns[c], st.spec.columns[c].width == 1 ? 1 : 2, st.rows_in_file, rows,
             H5T_NATIVE_DOUBLE, st.pending_values[c].data(),
             (at + st.spec.columns[c].name).c_str());
    append(st.step, 1, st.rows_in_file, rows, H5T_NATIVE_INT64, st.pending_step.data(),
           (at + "step").c_str());
    append(st.time, 1, st.rows_in_file, rows, H5T_NATIVE_DOUBLE, st.pending_time.data(),
           (at + "time").c_str());  // time last, as the time series'
    st.rows_in_file += rows;
    st.pending_time.clear();
    st.pending_step.clear();
    for (auto& v : st.pending_values) v.clear();
  }

  static void write_stream_csv(Stream& st) {
    if (!st.csv_pending.empty()) {
      const std::size_t n = std::fwrite(st.csv_pending.data(), 1, st.csv_pending.size(), st.csv);
      if (n != st.csv_pending.size())
        throw std::runtime_error(st.csv_path.string() + ": write failed");
      st.csv_pending.clear();
    }
    if (std::fflush(st.csv) != 0) throw std::runtime_error(st.csv_path.string() + ": write failed");
  }

  void flush_all() {
    write_pending_rows();
    for (Stream& st : streams) write_stream_rows(st);
    check(H5Fflush(file, H5F_SCOPE_LOCAL), "flush");
    write_csv_pending();
    for (Stream& st : streams) write_stream_csv(st);
  }

  // The whole XDMF file for the snapshots written so far. Every grid names the current extent of
  // /snapshots/position, which grows with each snapshot, so all grids are regenerated each time.
  // HyperSlab data items are Xdmf2 syntax: ParaView's "XDMF Reader" reads them, its Xdmf3
  // readers (5.11) skip them and show no points (docs/output.md).
  std::string xdmf_text() const {
    const std::string n = std::to_string(n_grains);
    const std::string s = std::to_string(snapshot_times.size());
    const std::string h5 = xml_escape(h5_name);
    std::string x;
    x += "<?xml version=\"1.0\" ?>\n";
    x += "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n";
    x += "<!-- Written by regolith (docs/output.md); data in " + h5 + " -->\n";
    x += "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n";
    x += "  <Domain>\n";
    x += "    <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    auto node_attribute = [&](const std::string& name, const char* type,
                              const std::string& data_item) {
      x += "        <Attribute Name=\"" + name + "\" AttributeType=\"" + type +
           "\" Center=\"Node\">\n";
      x += data_item;
      x += "        </Attribute>\n";
    };
    const std::string indent = "          ";
    // a constant (N) or (N,3) field
    auto constant = [&](const GrainField& f) {
      const auto [type, precision] = xdmf_type(f.type);
      return indent + "<DataItem Dimensions=\"" + n + (f.width == 3 ? " 3" : "") +
             "\" NumberType=\"" + type + "\" Precision=\"" + precision + "\" Format=\"HDF\">" + h5 +
             ":/grains/" + xml_escape(f.name) + "</DataItem>\n";
    };
    // snapshot i of an (S,N,3) dataset: start (i,0,0), stride (1,1,1), count (1,N,3); of an
    // (S,N) one: start (i,0), stride (1,1), count (1,N)
    auto slab_of = [&](std::size_t i, const std::string& rows, int width, NumberType t,
                       const std::string& path, const std::string& in) {
      const auto [type, precision] = xdmf_type(t);
      const std::string w = width == 3 ? " 3" : "";
      const std::string start = width == 3 ? " 0 0 1 1 1 1 " : " 0 1 1 1 ";
      // The text before the inner items names the slab: ParaView's XDMF Reader keys its cache of
      // a grid whose topology is read from HDF5 (the walls') by the text of the first DataItem
      // of its geometry, and without one prints "Cannot find DataItem element in geometry xml,
      // no caching possible" for every grid; a name per snapshot keeps moving walls moving.
      return in + "<DataItem ItemType=\"HyperSlab\" Dimensions=\"1 " + rows + w +
             "\" Type=\"HyperSlab\">" + path + " of snapshot " + std::to_string(i) + "\n" + in +
             "  <DataItem Dimensions=\"3 " + (width == 3 ? "3" : "2") +
             "\" Format=\"XML\" NumberType=\"UInt\">" + std::to_string(i) + start + rows + w +
             "</DataItem>\n" + in + "  <DataItem Dimensions=\"" + s + " " + rows + w +
             "\" NumberType=\"" + type + "\" Precision=\"" + precision + "\" Format=\"HDF\">" + h5 +
             ":" + path + "</DataItem>\n" + in + "</DataItem>\n";
    };
    for (std::size_t i = 0; i < snapshot_times.size(); ++i) {
      auto slab = [&](const GrainField& f) {
        return slab_of(i, n, f.width, f.type, "/snapshots/" + xml_escape(f.name), indent);
      };
      char name[32];
      std::snprintf(name, sizeof name, "snapshot_%06zu", i);
      x += std::string("      <Grid Name=\"") + name + "\" GridType=\"Uniform\">\n";
      x += "        <Time Value=\"" + format_double(snapshot_times[i]) + "\"/>\n";
      x += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n +
           "\" NodesPerElement=\"1\"/>\n";
      x += "        <Geometry GeometryType=\"XYZ\">\n";
      for (const GrainField& f : fields)
        if (f.name == "position") x += slab(f);
      x += "        </Geometry>\n";
      for (const GrainField& f : fields)
        if (f.name != "position")
          node_attribute(xml_escape(f.name), f.width == 3 ? "Vector" : "Scalar",
                         f.every_snapshot ? slab(f) : constant(f));
      x += "      </Grid>\n";
    }
    x += "    </Grid>\n";
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      const std::string name = xml_escape(meshes[m].name);
      const std::string nv = std::to_string(meshes[m].vertex_count);
      const std::string nt = std::to_string(meshes[m].triangles.size());
      x += "    <Grid Name=\"mesh " + name +
           "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
      for (std::size_t i = 0; i < snapshot_times.size(); ++i) {
        x += "      <Grid Name=\"" + name + "_" + std::to_string(i) + "\" GridType=\"Uniform\">\n";
        x += "        <Time Value=\"" + format_double(snapshot_times[i]) + "\"/>\n";
        x += "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"" + nt + "\">\n";
        x += "          <DataItem Dimensions=\"" + nt +
             " 3\" NumberType=\"UInt\" Precision=\"4\" Format=\"HDF\">" + h5 + ":/meshes/" + name +
             "</DataItem>\n";
        x += "        </Topology>\n";
        x += "        <Geometry GeometryType=\"XYZ\">\n";
        x += slab_of(i, nv, 3, NumberType::kFloat64, "/snapshots/mesh_vertices/" + name, indent);
        x += "        </Geometry>\n";
        x += "      </Grid>\n";
      }
      x += "    </Grid>\n";
    }
    x += "  </Domain>\n";
    x += "</Xdmf>\n";
    return x;
  }

  // Replaces STEM.xdmf through a temporary file and rename, so a reader never sees half of it.
  // Not fsynced: the XDMF file can be regenerated from the HDF5 file, and syncing every snapshot
  // would cost more than it protects.
  void write_xdmf() const {
    const std::string text = xdmf_text();
    const std::filesystem::path tmp = xdmf_path.string() + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) throw std::runtime_error(tmp.string() + ": cannot open for writing");
    const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) != 0 || !written) throw std::runtime_error(tmp.string() + ": write failed");
    std::error_code ec;
    std::filesystem::rename(tmp, xdmf_path, ec);
    if (ec) throw std::runtime_error(xdmf_path.string() + ": rename failed: " + ec.message());
  }
};

// ---------------------------------------------------------------------------------------------

RunOutput::RunOutput(const std::filesystem::path& dir, const std::string& stem,
                     const std::string& resolved_scenario_toml,
                     const std::vector<std::string>& material_names, const Particles& grains,
                     std::vector<GrainField> fields, std::vector<TimeSeriesColumn> columns,
                     std::vector<OutputMesh> meshes, std::vector<std::string> contact_bodies,
                     std::vector<SensorStream> sensors, std::int64_t continue_after_step)
    : impl_(std::make_unique<Impl>()) {
  // ':' separates file and dataset in the XDMF file's HDF references.
  if (stem.empty() || stem.find_first_of("/:") != std::string::npos)
    throw std::invalid_argument("RunOutput: output stem '" + stem +
                                "' must be non-empty and hold no '/' or ':'");
  validate_fields(fields);
  const std::size_t n = grains.size();
  for (const GrainField& f : fields)
    if (f.view(grains).grains != n)
      throw std::invalid_argument("RunOutput: the grains' arrays differ in length (" + f.name +
                                  ")");
  validate_columns(columns);

  Impl& o = *impl_;
  QuietHdf5Errors quiet;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create directory: " + ec.message());
  o.h5_name = stem + ".h5";
  o.h5_path = dir / o.h5_name;
  o.context = o.h5_path.string();
  o.xdmf_path = dir / (stem + ".xdmf");
  o.csv_path = dir / (stem + "_timeseries.csv");
  o.columns = std::move(columns);
  o.fields = std::move(fields);
  o.n_grains = n;
  for (const auto& c : o.columns) o.row_width += std::size_t(c.width);
  o.pending_values.resize(o.columns.size());
  o.meshes = std::move(meshes);
  o.contacts_on = !contact_bodies.empty();

  {  // the sensors' streams (their datasets are created or reopened below)
    std::set<std::string> names;
    for (SensorStream& spec : sensors) {
      if (spec.name.empty() || spec.name.find_first_of("/:") != std::string::npos ||
          spec.name == "." || spec.name == ".." || !names.insert(spec.name).second)
        throw std::invalid_argument("RunOutput: sensor name '" + spec.name +
                                    "' is empty, repeated or holds '/' or ':'");
      validate_columns(spec.columns);
      Impl::Stream& st = o.streams.emplace_back();
      st.spec = std::move(spec);
      for (const auto& c : st.spec.columns) st.width += std::size_t(c.width);
      st.pending_values.resize(st.spec.columns.size());
      st.csv_path = dir / (st.spec.name + "_imu" + st.spec.csv_suffix + ".csv");
    }
  }

  if (continue_after_step >= 0 && std::filesystem::exists(o.h5_path)) {
    o.continued = true;
    o.reopen(continue_after_step, grains);
    o.check(H5Fstart_swmr_write(o.file), "start SWMR writing");
    o.csv = o.rewrite_csv(o.csv_path, o.ts_time, o.ts_step, o.ts_columns, o.columns, o.rows_in_file,
                          "/timeseries");
    for (Impl::Stream& st : o.streams)
      st.csv = o.rewrite_csv(st.csv_path, st.time, st.step, st.columns, st.spec.columns,
                             st.rows_in_file, "/sensors/" + st.spec.name);
    o.write_xdmf();
    return;
  }

  // SWMR needs the latest file format (HDF5 >= 1.10 to read the file).
  Hid fapl = o.checked(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create property list");
  o.check(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "set format");
  o.file = o.checked(H5Fcreate(o.h5_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose,
                     "create file");
  o.write_string_attribute(o.file, "regolith_version", REGOLITH_VERSION);
  o.write_string_attribute(o.file, "units_note", kUnitsNote);
  o.write_scalar_attribute<int>(o.file, "regolith_output_version", H5T_STD_I32LE, H5T_NATIVE_INT,
                                1);

  {  // the resolved scenario, as one string
    Hid type = string_type(resolved_scenario_toml.size());
    Hid space = o.checked(H5Screate(H5S_SCALAR), H5Sclose, "create dataspace");
    Hid dset = o.checked(
        H5Dcreate2(o.file, "scenario", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose, "create dataset /scenario");
    const std::string text =
        resolved_scenario_toml.empty() ? std::string(1, '\0') : resolved_scenario_toml;
    o.check(H5Dwrite(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()), "write /scenario");
    o.describe(dset, "", "resolved scenario (TOML) the run was started with");
  }

  o.write_names(o.file, "materials", material_names,
                "material names; /grains/material indexes this list");

  o.order_rows(grains);
  {  // constant per-grain fields, written now
    Hid g = o.checked(H5Gcreate2(o.file, "grains", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                      "create group /grains");
    for (const GrainField& f : o.fields) {
      if (f.every_snapshot) continue;
      const hsize_t dims[2] = {n, 3};
      o.write_fixed(g, f.name.c_str(), stored_type(f.type), native_type(f.type),
                    f.width == 3 ? 2 : 1, dims, o.in_rows(f, f.view(grains)), f.unit,
                    f.description + (f.width == 3 ? ", (grain, xyz) in ascending id order"
                                                  : ", by grain in ascending id order"));
    }
  }

  {  // snapshots: one chunk per snapshot, so writing a snapshot touches one chunk per dataset
    Hid g = o.checked(H5Gcreate2(o.file, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      H5Gclose, "create group /snapshots");
    o.snap_time = o.create_extensible(g, "time", H5T_IEEE_F64LE, 1, nullptr, 64, 0, H5P_DEFAULT,
                                      "s", "simulated time of each snapshot");
    o.snap_step = o.create_extensible(g, "step", H5T_STD_I64LE, 1, nullptr, 64, 0, H5P_DEFAULT, "1",
                                      "step number of each snapshot");
    for (const GrainField& f : o.fields) {
      o.snap_fields.emplace_back();
      if (!f.every_snapshot) continue;
      const hsize_t tail[2] = {n, 3};
      o.snap_fields.back() = o.create_extensible(
          g, f.name, stored_type(f.type), f.width == 3 ? 3 : 2, tail, 1, kSnapshotGzipLevel,
          H5P_DEFAULT, f.unit,
          f.description + (f.width == 3 ? ", (snapshot, grain, xyz), grains in ascending id order"
                                        : ", (snapshot, grain), grains in ascending id order"));
    }
  }

  if (!o.meshes.empty()) {  // walls' surfaces: triangles once, vertices with every snapshot
    Hid g = o.checked(H5Gcreate2(o.file, "meshes", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                      "create group /meshes");
    Hid gv = o.checked(
        H5Gcreate2(o.file, "snapshots/mesh_vertices", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Gclose, "create group /snapshots/mesh_vertices");
    for (const OutputMesh& m : o.meshes) {
      const hsize_t dims[2] = {m.triangles.size(), 3};
      Hid t = o.write_fixed(
          g, m.name.c_str(), H5T_STD_U32LE, H5T_NATIVE_UINT32, 2, dims, m.triangles.data(), "1",
          "triangles of wall '" + m.name + "': indices into /snapshots/mesh_vertices/" + m.name +
              ", counter-clockwise seen from the grains' side");
      o.write_string_attribute(t, "wall_shape", m.shape);
      o.write_scalar_attribute<std::int32_t>(t, "one_sided", H5T_STD_I32LE, H5T_NATIVE_INT32,
                                             m.one_sided ? 1 : 0);
      const hsize_t tail[2] = {m.vertex_count, 3};
      o.snap_mesh_vertices.push_back(o.create_extensible(
          gv, m.name, H5T_IEEE_F64LE, 3, tail, 1, kSnapshotGzipLevel, H5P_DEFAULT, "m",
          "vertices of wall '" + m.name + "' in world coordinates, (snapshot, vertex, xyz)"));
    }
  }

  {  // time series: "a/b" column names become group a, dataset b
    Hid g = o.checked(H5Gcreate2(o.file, "timeseries", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      H5Gclose, "create group /timeseries");
    Hid lcpl = o.checked(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "create property list");
    o.check(H5Pset_create_intermediate_group(lcpl, 1), "set link creation");
    o.ts_time = o.create_extensible(g, "time", H5T_IEEE_F64LE, 1, nullptr, kRowsPerChunk, 0,
                                    H5P_DEFAULT, "s", "simulated time of each row");
    o.ts_step = o.create_extensible(g, "step", H5T_STD_I64LE, 1, nullptr, kRowsPerChunk, 0,
                                    H5P_DEFAULT, "1", "step number of each row");
    for (const auto& c : o.columns) {
      const hsize_t tail[1] = {hsize_t(c.width)};
      o.ts_columns.push_back(o.create_extensible(g, c.name, stored_type(c.type),
                                                 c.width == 1 ? 1 : 2, tail, kRowsPerChunk, 0, lcpl,
                                                 c.unit, c.description));
    }
  }

  if (o.contacts_on) {  // per-contact records of the bodies, on request
    Hid g = o.checked(H5Gcreate2(o.file, "contacts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      H5Gclose, "create group /contacts");
    o.write_names(g, "body_names", contact_bodies,
                  "names of the dynamic bodies; /contacts/body indexes this list");
    const hsize_t three[1] = {3};
    auto col = [&](const char* name, hid_t t, int rank, const char* unit, const char* what) {
      return o.create_extensible(g, name, t, rank, rank == 2 ? three : nullptr, kRowsPerChunk, 0,
                                 H5P_DEFAULT, unit, what);
    };
    o.c_time = col("time", H5T_IEEE_F64LE, 1, "s", "simulated time of the contact's step");
    o.c_step = col("step", H5T_STD_I64LE, 1, "1", "step of the contact");
    o.c_body = col("body", H5T_STD_I32LE, 1, "1", "index into /contacts/body_names");
    o.c_grain = col("grain_id", H5T_STD_I64LE, 1, "1", "id of the grain (as /grains/id)");
    o.c_point = col("point", H5T_IEEE_F64LE, 2, "m", "contact point");
    o.c_normal = col("normal", H5T_IEEE_F64LE, 2, "1", "unit normal, from the grain to the body");
    o.c_force = col("force", H5T_IEEE_F64LE, 2, "N", "force of the grain on the body");
    o.c_overlap = col("overlap", H5T_IEEE_F64LE, 1, "m", "overlap of grain and wall");
  }

  if (!o.streams.empty()) {  // each sensor's samples at its own rate
    Hid g = o.checked(H5Gcreate2(o.file, "sensors", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      H5Gclose, "create group /sensors");
    for (Impl::Stream& st : o.streams) {
      Hid sg = o.checked(H5Gcreate2(g, st.spec.name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                         H5Gclose, "create group /sensors/" + st.spec.name);
      st.time = o.create_extensible(sg, "time", H5T_IEEE_F64LE, 1, nullptr, kRowsPerChunk, 0,
                                    H5P_DEFAULT, "s", "end of each sample interval");
      st.step = o.create_extensible(sg, "step", H5T_STD_I64LE, 1, nullptr, kRowsPerChunk, 0,
                                    H5P_DEFAULT, "1", "step that closed each sample");
      for (const auto& c : st.spec.columns) {
        const hsize_t tail[1] = {hsize_t(c.width)};
        st.columns.push_back(o.create_extensible(sg, c.name, H5T_IEEE_F64LE, c.width == 1 ? 1 : 2,
                                                 tail, kRowsPerChunk, 0, H5P_DEFAULT, c.unit,
                                                 c.description));
      }
    }
  }

  // Every object exists now; from here on the file only grows, and readers may open it.
  o.check(H5Fstart_swmr_write(o.file), "start SWMR writing");

  o.csv = std::fopen(o.csv_path.c_str(), "wb");
  if (o.csv == nullptr) throw std::runtime_error(o.csv_path.string() + ": cannot open for writing");
  o.csv_pending = csv_header(o.columns) + "\n";
  o.write_csv_pending();
  for (Impl::Stream& st : o.streams) {
    st.csv = std::fopen(st.csv_path.c_str(), "wb");
    if (st.csv == nullptr)
      throw std::runtime_error(st.csv_path.string() + ": cannot open for writing");
    st.csv_pending = csv_header(st.spec.columns) + "\n";
    Impl::write_stream_csv(st);
  }
  o.write_xdmf();
}

RunOutput::~RunOutput() {
  if (!impl_) return;
  try {
    QuietHdf5Errors quiet;
    impl_->flush_all();
  } catch (const std::exception& e) {
    // A destructor cannot throw; call flush() before destruction to see this as an exception.
    std::cerr << "regolith: closing run output: " << e.what() << "\n";
  }
  // Datasets close before the file (member order is not relied on).
  Impl& o = *impl_;
  o.snap_time.reset();
  o.snap_step.reset();
  o.snap_fields.clear();
  o.snap_mesh_vertices.clear();
  for (Hid* h : {&o.c_time, &o.c_step, &o.c_body, &o.c_grain, &o.c_point, &o.c_normal, &o.c_force,
                 &o.c_overlap})
    h->reset();
  o.ts_time.reset();
  o.ts_step.reset();
  o.ts_columns.clear();
  for (Impl::Stream& st : o.streams) {
    st.time.reset();
    st.step.reset();
    st.columns.clear();
  }
  QuietHdf5Errors quiet;
  const hid_t file = o.file.release();
  if (file >= 0 && H5Fclose(file) < 0)
    std::cerr << "regolith: closing " << o.h5_path.string() << ": " << hdf5_error_text() << "\n";
}

void RunOutput::write_contacts(double time_s, std::int64_t step,
                               const std::vector<OutputContact>& c) {
  Impl& o = *impl_;
  if (!o.contacts_on) throw std::logic_error("RunOutput::write_contacts: contacts not enabled");
  QuietHdf5Errors quiet;
  const hsize_t n = c.size();
  std::vector<double> t(n, time_s), overlap(n);
  std::vector<std::int64_t> st(n, step), grain(n);
  std::vector<std::int32_t> body(n);
  std::vector<Vec3> point(n), normal(n), force(n);
  for (hsize_t k = 0; k < n; ++k) {
    body[k] = c[k].body;
    grain[k] = c[k].grain_id;
    point[k] = c[k].point;
    normal[k] = c[k].normal;
    force[k] = c[k].force;
    overlap[k] = c[k].overlap;
  }
  const hsize_t r = o.contact_rows;
  o.append(o.c_step, 1, r, n, H5T_NATIVE_INT64, st.data(), "/contacts/step");
  o.append(o.c_body, 1, r, n, H5T_NATIVE_INT32, body.data(), "/contacts/body");
  o.append(o.c_grain, 1, r, n, H5T_NATIVE_INT64, grain.data(), "/contacts/grain_id");
  o.append(o.c_point, 2, r, n, H5T_NATIVE_DOUBLE, point.data(), "/contacts/point");
  o.append(o.c_normal, 2, r, n, H5T_NATIVE_DOUBLE, normal.data(), "/contacts/normal");
  o.append(o.c_force, 2, r, n, H5T_NATIVE_DOUBLE, force.data(), "/contacts/force");
  o.append(o.c_overlap, 1, r, n, H5T_NATIVE_DOUBLE, overlap.data(), "/contacts/overlap");
  // time last: a SWMR reader sizing the table by /contacts/time finds the other columns complete
  o.append(o.c_time, 1, r, n, H5T_NATIVE_DOUBLE, t.data(), "/contacts/time");
  o.contact_rows += n;
}

void RunOutput::write_snapshot(double time_s, std::int64_t step, const Particles& grains,
                               const std::vector<std::vector<Vec3>>& mesh_vertices) {
  Impl& o = *impl_;
  if (mesh_vertices.size() != o.meshes.size())
    throw std::invalid_argument("RunOutput::write_snapshot: vertices of " +
                                std::to_string(mesh_vertices.size()) + " meshes, the file has " +
                                std::to_string(o.meshes.size()));
  for (std::size_t m = 0; m < o.meshes.size(); ++m)
    if (mesh_vertices[m].size() != o.meshes[m].vertex_count)
      throw std::invalid_argument("RunOutput::write_snapshot: mesh '" + o.meshes[m].name +
                                  "' has " + std::to_string(o.meshes[m].vertex_count) +
                                  " vertices, given " + std::to_string(mesh_vertices[m].size()));
  std::vector<FieldView> views;
  for (const GrainField& f : o.fields) {
    views.push_back(f.every_snapshot ? f.view(grains) : FieldView{});
    if (f.every_snapshot && views.back().grains != o.n_grains)
      throw std::invalid_argument(
          "RunOutput::write_snapshot: " + std::to_string(views.back().grains) + " grains in " +
          f.name + ", the run file holds " + std::to_string(o.n_grains));
  }
  o.order_rows(grains);
  QuietHdf5Errors quiet;
  const hsize_t s = o.snapshot_times.size();
  for (std::size_t k = 0; k < o.fields.size(); ++k)
    if (o.fields[k].every_snapshot)
      o.append(o.snap_fields[k], o.fields[k].width == 3 ? 3 : 2, s, 1,
               native_type(o.fields[k].type), o.in_rows(o.fields[k], views[k]),
               ("/snapshots/" + o.fields[k].name).c_str());
  for (std::size_t m = 0; m < o.meshes.size(); ++m)
    o.append(o.snap_mesh_vertices[m], 3, s, 1, H5T_NATIVE_DOUBLE, mesh_vertices[m].data(),
             o.meshes[m].name.c_str());
  o.append(o.snap_step, 1, s, 1, H5T_NATIVE_INT64, &step, "/snapshots/step");
  // time last: a SWMR reader sizing the snapshots by /snapshots/time finds the arrays complete
  o.append(o.snap_time, 1, s, 1, H5T_NATIVE_DOUBLE, &time_s, "/snapshots/time");
  o.snapshot_times.push_back(time_s);
  o.snapshot_steps.push_back(step);
  o.flush_all();
  o.write_xdmf();  // only now is the snapshot in the file
}

void RunOutput::append_row(double time_s, std::int64_t step, const std::vector<double>& values) {
  Impl& o = *impl_;
  if (values.size() != o.row_width)
    throw std::invalid_argument("RunOutput::append_row: " + std::to_string(values.size()) +
                                " values, the columns need " + std::to_string(o.row_width));
  o.pending_time.push_back(time_s);
  o.pending_step.push_back(step);
  o.last_row_step = step;
  std::string line = format_double(time_s) + "," + std::to_string(step);
  std::size_t k = 0;
  for (std::size_t c = 0; c < o.columns.size(); ++c)
    for (int j = 0; j < o.columns[c].width; ++j, ++k) {
      o.pending_values[c].push_back(values[k]);
      line += ",";
      line += format_value(values[k], o.columns[c].type);
    }
  o.csv_pending += line;
  o.csv_pending += '\n';
  if (o.pending_time.size() >= kRowBatch) {
    QuietHdf5Errors quiet;
    o.write_pending_rows();
  }
  if (o.csv_pending.size() >= kCsvBatchBytes) o.write_csv_pending();
}

void RunOutput::append_sensor_row(std::size_t sensor, double time_s, std::int64_t step,
                                  const std::vector<double>& values) {
  Impl& o = *impl_;
  if (sensor >= o.streams.size())
    throw std::invalid_argument("RunOutput::append_sensor_row: no sensor " +
                                std::to_string(sensor));
  Impl::Stream& st = o.streams[sensor];
  if (values.size() != st.width)
    throw std::invalid_argument("RunOutput::append_sensor_row: " + std::to_string(values.size()) +
                                " values, sensor '" + st.spec.name + "' needs " +
                                std::to_string(st.width));
  st.pending_time.push_back(time_s);
  st.pending_step.push_back(step);
  std::string line = format_double(time_s) + "," + std::to_string(step);
  std::size_t k = 0;
  for (std::size_t c = 0; c < st.spec.columns.size(); ++c)
    for (int j = 0; j < st.spec.columns[c].width; ++j, ++k) {
      st.pending_values[c].push_back(values[k]);
      line += ",";
      line += format_double(values[k]);
    }
  st.csv_pending += line;
  st.csv_pending += '\n';
  if (st.pending_time.size() >= kRowBatch) {
    QuietHdf5Errors quiet;
    o.write_stream_rows(st);
  }
  if (st.csv_pending.size() >= kCsvBatchBytes) Impl::write_stream_csv(st);
}

std::filesystem::path RunOutput::sensor_csv_path(std::size_t sensor) const {
  return impl_->streams.at(sensor).csv_path;
}

void RunOutput::flush() {
  QuietHdf5Errors quiet;
  impl_->flush_all();
}

bool RunOutput::continued() const {
  return impl_->continued;
}
std::int64_t RunOutput::last_snapshot_step() const {
  return impl_->snapshot_steps.empty() ? -1 : impl_->snapshot_steps.back();
}

std::int64_t RunOutput::last_row_step() const {
  return impl_->last_row_step;
}

std::filesystem::path RunOutput::h5_path() const {
  return impl_->h5_path;
}
std::filesystem::path RunOutput::xdmf_path() const {
  return impl_->xdmf_path;
}
std::filesystem::path RunOutput::csv_path() const {
  return impl_->csv_path;
}

}  // namespace regolith
