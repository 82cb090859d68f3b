// Small RAII and error helpers over the HDF5 C API, shared by the run file and checkpoints.
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace regolith::hdf5 {

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Hid {
 public:
  Hid() = default;
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() { reset(); }
  void reset() {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t get() const { return id_; }
  hid_t release() { return std::exchange(id_, H5I_INVALID_HID); }
  operator hid_t() const { return id_; }  // NOLINT: handles are passed to the C API everywhere

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

// Turns HDF5's automatic error printing off for a scope: errors are reported through exceptions
// that carry the text of the HDF5 error stack instead.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The two innermost (most specific) descriptions on HDF5's error stack; the outer ones only
// repeat that the API call failed.
inline std::string hdf5_error_text() {
  std::string text;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        auto& s = *static_cast<std::string*>(out);
        if (n >= 2) return 1;  // stop the walk
        if (e->desc != nullptr && e->desc[0] != '\0') {
          if (!s.empty()) s += "; ";
          s += e->desc;
        }
        return 0;
      },
      &text);
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text.empty() ? std::string("no HDF5 error details") : text;
}

// Fixed-length UTF-8 string type of `size` bytes (at least 1: HDF5 has no empty string type).
// Null-padded rather than null-terminated so a string may fill its type exactly. Fixed-length
// rather than variable-length strings because SWMR does not support variable-length data.
inline Hid string_type(std::size_t size) {
  Hid t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t, size == 0 ? 1 : size);
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

// Error context and attribute writers shared by the run file and checkpoint writers: every
// failure names `context` (the file, and what was being written) and HDF5's own message.
struct CheckedWriter {
  std::string context;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(context + ": " + what + ": " + hdf5_error_text());
  }
  void check(herr_t status, const std::string& what) const {
    if (status < 0) fail(what);
  }
  Hid checked(hid_t id, herr_t (*close)(hid_t), const std::string& what) const {
    if (id < 0) fail(what);
    return Hid(id, close);
  }
  void write_string_attribute(hid_t obj, const char* name, const std::string& value) const {
    Hid type = string_type(value.size());
    Hid space = checked(H5Screate(H5S_SCALAR), H5Sclose, "create dataspace");
    Hid attr = checked(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                       std::string("create attribute ") + name);
    const std::string padded = value.empty() ? std::string(1, '\0') : value;
    check(H5Awrite(attr, type, padded.data()), std::string("write attribute ") + name);
  }
  template <class T>
  void write_scalar_attribute(hid_t obj, const char* name, hid_t file_type, hid_t mem_type,
                              T value) const {
    Hid space = checked(H5Screate(H5S_SCALAR), H5Sclose, "create dataspace");
    Hid attr = checked(H5Acreate2(obj, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                       std::string("create attribute ") + name);
    check(H5Awrite(attr, mem_type, &value), std::string("write attribute ") + name);
  }
};

}  // namespace regolith::hdf5
