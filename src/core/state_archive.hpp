// The seam between the state of a run and the file it is kept in. Each part of the state
// (grains, the lists and their contact history, bodies, joints) describes itself once, in one
// `serialize(StateArchive&)` that names each field, its element type, its shape and its unit:
// the same function writes the part (the archive reads the fields) and reads it back (the
// archive fills them). Fields sit in named groups, as datasets in HDF5 groups; the HDF5
// implementation is in io/checkpoint.cpp, and nothing here knows the file format.
//
// Element types are exact: a double is written and read as IEEE binary64 without conversion,
// an index as uint32, so a round trip is bit for bit. A reader refuses a field whose type or
// shape differs from the one the part declares (fail(), which names the file and the field).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "types.hpp"

namespace regolith {

class StateArchive {
 public:
  virtual ~StateArchive() = default;

  virtual bool reading() const = 0;

  // Enters the group `name` below the current one (creates it when writing; when reading it must
  // exist), and leaves it again. Group names are any text: the archive escapes what the file
  // format cannot hold.
  virtual void enter(const std::string& name) = 0;
  virtual void leave() = 0;
  // Reading: whether the current group holds a field or group of this name (the contact history
  // keeps only the quantities its sub-models use); writing: false.
  virtual bool has(const std::string& name) const = 0;
  // Reading: the names of the current group's subgroups, in the order they were written.
  virtual std::vector<std::string> groups() const = 0;
  // Refuses the file: throws, naming the file and the current group, with `what` as the reason.
  [[noreturn]] virtual void fail(const std::string& what) const = 0;

  // One scalar, string or array field. `unit` is written beside it (SI; "1" for a count or
  // index). An array of Vec3 has shape (n,3); `block` > 0 gives shape (n/block, block, ...),
  // for a fixed number of entries per row (the contact slots of a grain).
  void field(const char* name, double& x, const char* unit) { scalar(name, Type::kF64, &x, unit); }
  void field(const char* name, std::int64_t& x, const char* unit) {
    scalar(name, Type::kI64, &x, unit);
  }
  void field(const char* name, std::string& text) { string(name, text); }
  void field(const char* name, Vec3& v, const char* unit) {
    fixed(name, Type::kF64, {3}, v.data(), unit);
  }
  // Shape (3,3), row i holding m(i, .): the matrix as written on paper.
  void field(const char* name, Mat3& m, const char* unit) {
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> rows = m;
    fixed(name, Type::kF64, {3, 3}, rows.data(), unit);
    if (reading()) m = rows;
  }
  template <class T>
  void field(const char* name, std::vector<T>& v, const char* unit, std::size_t block = 0) {
    using E = Element<T>;
    std::vector<std::size_t> inner;
    if (block > 0) inner.push_back(block);
    if (E::width > 1) inner.push_back(E::width);
    const std::size_t per = block > 0 ? block : 1;
    if (!reading()) {
      if (v.size() % per != 0) fail(std::string(name) + ": not a whole number of rows");
      array(name, E::type, v.size() / per, inner, v.data(), unit);
      return;
    }
    v.resize(rows(name, E::type, inner) * per);
    read_array(name, v.data());
  }

 protected:
  enum class Type { kF64, kI64, kU32, kU16, kI32 };

  // Writing: one scalar of `type` at `data`; reading: into `data`.
  virtual void scalar(const char* name, Type type, void* data, const char* unit) = 0;
  virtual void string(const char* name, std::string& text) = 0;
  // Writing: an array of shape (inner) at `data`; reading: checks the shape and fills `data`.
  virtual void fixed(const char* name, Type type, const std::vector<std::size_t>& inner, void* data,
                     const char* unit) = 0;
  // Writing: an array of shape (rows, inner...).
  virtual void array(const char* name, Type type, std::size_t rows,
                     const std::vector<std::size_t>& inner, const void* data, const char* unit) = 0;
  // Reading: the number of rows of an array of shape (rows, inner...) of `type` (fails on any
  // other type or shape), then its elements.
  virtual std::size_t rows(const char* name, Type type, const std::vector<std::size_t>& inner) = 0;
  virtual void read_array(const char* name, void* data) = 0;

 private:
  template <class T>
  struct Element;
};

template <>
struct StateArchive::Element<double> {
  static constexpr Type type = Type::kF64;
  static constexpr std::size_t width = 1;
};
template <>
struct StateArchive::Element<Vec3> {
  static constexpr Type type = Type::kF64;
  static constexpr std::size_t width = 3;
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
};
template <>
struct StateArchive::Element<Eigen::Matrix<std::int32_t, 3, 1>> {
  static constexpr Type type = Type::kI32;
  static constexpr std::size_t width = 3;
  static_assert(sizeof(Eigen::Matrix<std::int32_t, 3, 1>) == 3 * sizeof(std::int32_t),
                "an image must be three packed int32");
};
template <>
struct StateArchive::Element<std::int64_t> {
  static constexpr Type type = Type::kI64;
  static constexpr std::size_t width = 1;
};
template <>
struct StateArchive::Element<std::uint32_t> {
  static constexpr Type type = Type::kU32;
  static constexpr std::size_t width = 1;
};
template <>
struct StateArchive::Element<std::uint16_t> {
  static constexpr Type type = Type::kU16;
  static constexpr std::size_t width = 1;
};

// Enters a group for the lifetime of the scope.
class ArchiveGroup {
 public:
  ArchiveGroup(StateArchive& ar, const std::string& name) : ar_(ar) { ar_.enter(name); }
  ~ArchiveGroup() { ar_.leave(); }
  ArchiveGroup(const ArchiveGroup&) = delete;
  ArchiveGroup& operator=(const ArchiveGroup&) = delete;

 private:
  StateArchive& ar_;
};

// A part of the state that has a name in the scenario (a wall's list, a body, a joint).
template <class T>
struct Named {
  std::string name;
  T state;
};

// A named collection in group `group`: one subgroup per element, in the order of `items`, read
// back in the order written. The subgroup is called by the element's name (a second element of
// the same name, or one without a name, gets "#index" appended), and its field `name` holds the
// name exactly. T::serialize(StateArchive&) writes one element's fields.
template <class T>
void serialize_named(StateArchive& ar, const char* group, std::vector<Named<T>>& items) {
  ArchiveGroup g(ar, group);
  std::vector<std::string> keys;
  if (ar.reading()) {
    keys = ar.groups();
    items.assign(keys.size(), {});
  } else {
    for (std::size_t i = 0; i < items.size(); ++i) {
      std::string key = items[i].name;
      for (std::size_t k = 0; k < i && !key.empty(); ++k)
        if (keys[k] == key) key.clear();
      keys.push_back(key.empty() ? items[i].name + "#" + std::to_string(i) : key);
    }
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    ArchiveGroup one(ar, keys[i]);
    ar.field("name", items[i].name);
    items[i].state.serialize(ar);
  }
}

}  // namespace regolith
