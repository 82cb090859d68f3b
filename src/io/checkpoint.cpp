// Checkpoint files: the state's fields (core/state_archive.hpp) as HDF5 datasets in groups,
// doubles stored as IEEE binary64 and read back without conversion, so a restart continues bit
// for bit. Layout: docs/output.md.
//
// Crash safety: the file is written as PATH.tmp, closed, fsynced, renamed over PATH and the
// directory fsynced, so PATH is always either the previous checkpoint or the new one, complete.
// Every array with data carries HDF5's Fletcher-32 checksum, and scalars and small fixed arrays
// are stored in their object headers (compact layout), which the latest file format checksums,
// so bit rot in the data (not only in HDF5's own metadata) is caught on reading.
#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "core/error.hpp"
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

// Upper bound on one chunk: HDF5 limits chunks to 4 GiB, and the checksum is per chunk.
constexpr hsize_t kMaxChunkBytes = hsize_t(8) << 20;
// Scalars and strings up to this size sit in their object header (HDF5 allows 64 KiB).
constexpr std::size_t kMaxCompactBytes = 32 << 10;

// A group name for any text: HDF5 names cannot hold '/', nor be "." or empty.
std::string escape(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (c == '%')
      out += "%25";
    else if (c == '/')
      out += "%2F";
    else
      out += c;
  }
  return out == "." ? "%2E" : out.empty() ? "%00" : out;
}
std::string unescape(const std::string& key) {
  if (key == "%00") return "";
  std::string out;
  for (std::size_t i = 0; i < key.size(); ++i) {
    if (key[i] == '%' && i + 2 < key.size() &&
        std::isxdigit(static_cast<unsigned char>(key[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(key[i + 2]))) {
      out += char(std::stoi(key.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += key[i];
    }
  }
  return out;
}

// Storage and memory types of each element type of the archive.
struct Types {
  hid_t file, memory;
};

// Names of the groups entered, for messages: "/lists/walls/floor".
std::string joined(const std::vector<std::string>& path, const char* leaf = nullptr) {
  std::string s;
  for (const std::string& p : path) s += "/" + p;
  if (leaf != nullptr) s += std::string("/") + leaf;
  return s.empty() ? "/" : s;
}

// ---- writing ---------------------------------------------------------------------------------

class Hdf5Writer final : public StateArchive {
 public:
  explicit Hdf5Writer(const std::filesystem::path& path) {
    io_.context = path.string() + ": writing checkpoint";
    Hid fapl = io_.checked(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create property list");
    // Latest format: its superblock and object headers carry checksums (HDF5 >= 1.10 to read).
    io_.check(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "set format");
    // Strong close: H5Fclose really closes the file, so the fsync after it sees every byte.
    io_.check(H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG), "set close degree");
    file_ = io_.checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose,
                        "create file");
    io_.write_scalar_attribute<int>(file_, "regolith_checkpoint_version", H5T_STD_I32LE,
                                    H5T_NATIVE_INT, kCheckpointVersion);
    io_.write_string_attribute(file_, "regolith_version", REGOLITH_VERSION);
  }
  void close() {
    if (!open_.empty()) throw std::logic_error("checkpoint writer closed inside a group");
    io_.check(H5Fclose(file_.release()), "close file");
  }

  bool reading() const override { return false; }
  void enter(const std::string& name) override {
    // groups list their members in the order written (readers get them back in that order)
    Hid gcpl = io_.checked(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "create property list");
    io_.check(H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
              "track creation order");
    const std::string key = escape(name);
    open_.push_back(io_.checked(H5Gcreate2(here(), key.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT),
                                H5Gclose, "create group " + joined(path_, key.c_str())));
    path_.push_back(key);
  }
  void leave() override {
    open_.pop_back();
    path_.pop_back();
  }
  bool has(const std::string&) const override { return false; }
  std::vector<std::string> groups() const override { return {}; }
  [[noreturn]] void fail(const std::string& what) const override {
    throw std::runtime_error(io_.context + ": " + joined(path_) + ": " + what);
  }

 protected:
  void scalar(const char* name, Type type, void* data, const char* unit) override {
    dataset(name, types(type).file, nullptr, 0, types(type).memory, data, unit);
  }
  void string(const char* name, std::string& text) override {
    Hid type = string_type(text.size());
    const std::string padded = text.empty() ? std::string(1, '\0') : text;
    dataset(name, type, nullptr, 0, type, padded.data(), "");
  }
  void fixed(const char* name, Type type, const std::vector<std::size_t>& inner, void* data,
             const char* unit) override {
    const std::vector<hsize_t> dims(inner.begin(), inner.end());
    dataset(name, types(type).file, dims.data(), int(dims.size()), types(type).memory, data, unit);
  }
  void array(const char* name, Type type, std::size_t rows, const std::vector<std::size_t>& inner,
             const void* data, const char* unit) override {
    std::vector<hsize_t> dims{hsize_t(rows)};
    dims.insert(dims.end(), inner.begin(), inner.end());
    const int rank = int(dims.size());
    Hid space = io_.checked(H5Screate_simple(rank, dims.data(), nullptr), H5Sclose, "dataspace");
    Hid dcpl = io_.checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create property list");
    hsize_t row_bytes = H5Tget_size(types(type).file);
    for (std::size_t d : inner) row_bytes *= d;
    const std::string where = joined(path_, name);
    if (rows > 0 && row_bytes > 0) {
      // Fletcher-32 needs a chunked layout; chunks cannot be empty, hence only with data.
      std::vector<hsize_t> chunk = dims;
      chunk[0] = std::clamp<hsize_t>(kMaxChunkBytes / row_bytes, 1, rows);
      io_.check(H5Pset_chunk(dcpl, rank, chunk.data()), "set chunk size of " + where);
      io_.check(H5Pset_fletcher32(dcpl), "set checksum of " + where);
    }
    Hid dset = io_.checked(
        H5Dcreate2(here(), name, types(type).file, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose,
        "create dataset " + where);
    if (rows > 0)
      io_.check(H5Dwrite(dset, types(type).memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
                "write " + where);
    io_.write_string_attribute(dset, "unit", unit);
  }
  std::size_t rows(const char*, Type, const std::vector<std::size_t>&) override {
    throw std::logic_error("rows() on a checkpoint writer");
  }
  void read_array(const char*, void*) override {
    throw std::logic_error("read_array() on a checkpoint writer");
  }

 private:
  static Types types(Type t) {
    switch (t) {
      case Type::kF64:
        return {H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE};
      case Type::kI64:
        return {H5T_STD_I64LE, H5T_NATIVE_INT64};
      case Type::kU32:
        return {H5T_STD_U32LE, H5T_NATIVE_UINT32};
      case Type::kU16:
        return {H5T_STD_U16LE, H5T_NATIVE_UINT16};
      case Type::kI32:
        return {H5T_STD_I32LE, H5T_NATIVE_INT32};
    }
    throw std::logic_error("element type");
  }
  hid_t here() const { return open_.empty() ? file_.get() : open_.back().get(); }

  // A scalar (rank 0) or small fixed array, stored in its object header (compact layout).
  void dataset(const char* name, hid_t file_type, const hsize_t* dims, int rank, hid_t mem_type,
               const void* data, const char* unit) {
    const std::string where = joined(path_, name);
    Hid space = rank == 0
                    ? io_.checked(H5Screate(H5S_SCALAR), H5Sclose, "dataspace")
                    : io_.checked(H5Screate_simple(rank, dims, nullptr), H5Sclose, "dataspace");
    Hid dcpl = io_.checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create property list");
    std::size_t bytes = H5Tget_size(file_type);
    for (int d = 0; d < rank; ++d) bytes *= dims[d];
    if (bytes <= kMaxCompactBytes)
      io_.check(H5Pset_layout(dcpl, H5D_COMPACT), "set layout of " + where);
    Hid dset =
        io_.checked(H5Dcreate2(here(), name, file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                    H5Dclose, "create dataset " + where);
    io_.check(H5Dwrite(dset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + where);
    io_.write_string_attribute(dset, "unit", unit);
  }

  hdf5::CheckedWriter io_;  // errors name the file and HDF5's reason
  Hid file_;
  std::vector<Hid> open_;  // the groups entered, innermost last
  std::vector<std::string> path_;
};

// fsync of a file or directory opened read-only: Linux syncs the inode's data either way.
void fsync_path(const std::filesystem::path& p, bool directory) {
  const int fd = ::open(p.c_str(), O_RDONLY | (directory ? O_DIRECTORY : 0) | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(p.string() + ": open for fsync: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw std::runtime_error(p.string() + ": fsync: " + std::strerror(err));
}

// ---- reading ---------------------------------------------------------------------------------

class Hdf5Reader final : public StateArchive {
 public:
  explicit Hdf5Reader(std::filesystem::path path) : file_path_(std::move(path)) {
    std::error_code ec;
    if (!std::filesystem::exists(file_path_, ec)) refuse("the file does not exist");
    if (!std::filesystem::is_regular_file(file_path_, ec)) refuse("not a regular file");
    const htri_t is_hdf5 = H5Fis_hdf5(file_path_.c_str());
    if (is_hdf5 < 0) refuse_hdf5("cannot read the file");
    if (is_hdf5 == 0) refuse("not an HDF5 file");
    file_ = checked(H5Fopen(file_path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                    "HDF5 cannot open it (truncated or corrupt?)");
    if (H5Aexists(file_, "regolith_checkpoint_version") <= 0)
      refuse("an HDF5 file without the root attribute 'regolith_checkpoint_version'");
    Hid attr = checked(H5Aopen(file_, "regolith_checkpoint_version", H5P_DEFAULT), H5Aclose,
                       "open attribute regolith_checkpoint_version");
    Hid type = checked(H5Aget_type(attr), H5Tclose, "type of regolith_checkpoint_version");
    int version = 0;
    if (H5Tget_class(type) != H5T_INTEGER || H5Aread(attr, H5T_NATIVE_INT, &version) < 0)
      refuse("the root attribute 'regolith_checkpoint_version' is no integer");
    if (version != kCheckpointVersion)
      refuse("checkpoint format version " + std::to_string(version) + ", this build reads " +
             std::to_string(kCheckpointVersion) +
             (version < kCheckpointVersion ? " (written by an older regolith: settle or run again "
                                             "to write a new one)"
                                           : ""));
  }

  bool reading() const override { return true; }
  void enter(const std::string& name) override {
    const std::string key = escape(name);
    const std::string where = joined(where_, key.c_str());
    if (H5Lexists(here(), key.c_str(), H5P_DEFAULT) <= 0) refuse("no group " + where);
    open_.push_back(
        checked(H5Gopen2(here(), key.c_str(), H5P_DEFAULT), H5Gclose, "open group " + where));
    where_.push_back(key);
  }
  void leave() override {
    open_.pop_back();
    where_.pop_back();
  }
  bool has(const std::string& name) const override {
    return H5Lexists(here(), escape(name).c_str(), H5P_DEFAULT) > 0;
  }
  std::vector<std::string> groups() const override {
    std::vector<std::string> keys;
    const herr_t rc = H5Literate(
        here(), H5_INDEX_CRT_ORDER, H5_ITER_INC, nullptr,
        [](hid_t loc, const char* name, const H5L_info_t*, void* out) -> herr_t {
          H5O_info_t info;
          if (H5Oget_info_by_name2(loc, name, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return -1;
          if (info.type == H5O_TYPE_GROUP)
            static_cast<std::vector<std::string>*>(out)->push_back(name);
          return 0;
        },
        &keys);
    if (rc < 0) refuse_hdf5("list the groups in " + joined(where_));
    for (std::string& k : keys) k = unescape(k);
    return keys;
  }
  [[noreturn]] void fail(const std::string& what) const override {
    refuse(joined(where_) + ": " + what);
  }

 protected:
  void scalar(const char* name, Type type, void* data, const char*) override {
    Hid dset = open(name, type);
    if (dims_of(dset, name).size() != 0) refuse(joined(where_, name) + " is not a scalar");
    read(dset, name, memory_type(type), data);
  }
  void string(const char* name, std::string& text) override {
    Hid dset = open(name);
    const std::string where = joined(where_, name);
    Hid type = checked(H5Dget_type(dset), H5Tclose, "type of " + where);
    if (H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) != 0)
      refuse(where + " is not a fixed-length string");
    std::string buf(H5Tget_size(type), '\0');
    if (H5Dread(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      refuse_hdf5("read " + where);
    buf.resize(std::strlen(buf.c_str()));  // drop the null padding
    text = buf;
  }
  void fixed(const char* name, Type type, const std::vector<std::size_t>& inner, void* data,
             const char*) override {
    Hid dset = open(name, type);
    if (dims_of(dset, name) != std::vector<hsize_t>(inner.begin(), inner.end()))
      refuse(joined(where_, name) + " has the wrong shape");
    read(dset, name, memory_type(type), data);
  }
  void array(const char*, Type, std::size_t, const std::vector<std::size_t>&, const void*,
             const char*) override {
    throw std::logic_error("array() on a checkpoint reader");
  }
  std::size_t rows(const char* name, Type type, const std::vector<std::size_t>& inner) override {
    pending_ = open(name, type);
    pending_type_ = memory_type(type);
    const std::vector<hsize_t> dims = dims_of(pending_, name);
    if (dims.size() != inner.size() + 1 ||
        !std::equal(inner.begin(), inner.end(), dims.begin() + 1))
      refuse(joined(where_, name) + " has the wrong shape");
    pending_rows_ = dims[0];
    return std::size_t(dims[0]);
  }
  void read_array(const char* name, void* data) override {
    Hid dset = std::move(pending_);
    if (pending_rows_ > 0) read(dset, name, pending_type_, data);
  }

 private:
  [[noreturn]] void refuse(const std::string& what) const {
    throw InputError(file_path_.string(), "", "", "not a readable regolith checkpoint: " + what);
  }
  [[noreturn]] void refuse_hdf5(const std::string& what) const {
    refuse(what + " (" + hdf5_error_text() + ")");
  }
  Hid checked(hid_t id, herr_t (*close)(hid_t), const std::string& what) const {
    if (id < 0) refuse_hdf5(what);
    return Hid(id, close);
  }
  hid_t here() const { return open_.empty() ? file_.get() : open_.back().get(); }
  static hid_t file_type(Type t) {
    switch (t) {
      case Type::kF64:
        return H5T_IEEE_F64LE;
      case Type::kI64:
        return H5T_STD_I64LE;
      case Type::kU32:
        return H5T_STD_U32LE;
      case Type::kU16:
        return H5T_STD_U16LE;
      case Type::kI32:
        return H5T_STD_I32LE;
    }
    throw std::logic_error("element type");
  }
  static hid_t memory_type(Type t) {
    switch (t) {
      case Type::kF64:
        return H5T_NATIVE_DOUBLE;
      case Type::kI64:
        return H5T_NATIVE_INT64;
      case Type::kU32:
        return H5T_NATIVE_UINT32;
      case Type::kU16:
        return H5T_NATIVE_UINT16;
      case Type::kI32:
        return H5T_NATIVE_INT32;
    }
    throw std::logic_error("element type");
  }
  Hid open(const char* name) const {
    const std::string where = joined(where_, name);
    if (H5Lexists(here(), name, H5P_DEFAULT) <= 0) refuse("no dataset " + where);
    return checked(H5Dopen2(here(), name, H5P_DEFAULT), H5Dclose, "open " + where);
  }
  // The dataset, which must hold exactly `type`: no conversion on reading.
  Hid open(const char* name, Type type) const {
    Hid dset = open(name);
    const std::string where = joined(where_, name);
    Hid t = checked(H5Dget_type(dset), H5Tclose, "type of " + where);
    if (H5Tequal(t, file_type(type)) <= 0) refuse(where + " has the wrong element type");
    return dset;
  }
  std::vector<hsize_t> dims_of(hid_t dset, const char* name) const {
    Hid space = checked(H5Dget_space(dset), H5Sclose, "dataspace of " + joined(where_, name));
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank < 0) refuse_hdf5("dataspace of " + joined(where_, name));
    std::vector<hsize_t> dims(std::size_t(rank), 0);
    if (rank > 0 && H5Sget_simple_extent_dims(space, dims.data(), nullptr) < 0)
      refuse_hdf5("dataspace of " + joined(where_, name));
    return dims;
  }
  void read(hid_t dset, const char* name, hid_t mem_type, void* data) const {
    if (H5Dread(dset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
      refuse_hdf5("read " + joined(where_, name) + " (truncated or corrupt data)");
  }

  std::filesystem::path file_path_;
  Hid file_;
  std::vector<Hid> open_;
  std::vector<std::string> where_;  // the groups entered, for messages
  Hid pending_;                     // the array rows() opened, which read_array() reads
  hid_t pending_type_ = H5I_INVALID_HID;
  hsize_t pending_rows_ = 0;
};

}  // namespace

void write_checkpoint_file(const std::filesystem::path& path,
                           const std::function<void(StateArchive&)>& serialize) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  QuietHdf5Errors quiet;
  try {
    {
      Hdf5Writer writer(tmp);
      serialize(writer);
      writer.close();
    }
    fsync_path(tmp, false);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw std::runtime_error(path.string() + ": rename from .tmp: " + ec.message());
    // The rename itself is only durable once the directory entry is on disk.
    const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
    fsync_path(dir, true);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);  // leave the previous checkpoint, not a half-written one
    throw;
  }
}

void read_checkpoint_file(const std::filesystem::path& path,
                          const std::function<void(StateArchive&)>& serialize) {
  QuietHdf5Errors quiet;
  Hdf5Reader reader(path);
  serialize(reader);
}

}  // namespace regolith
