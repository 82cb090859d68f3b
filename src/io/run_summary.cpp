#include "io/run_summary.hpp"

#include <cstdint>
#include <fstream>
#include <stdexcept>

#include "io/hdf5_util.hpp"

namespace regolith {

namespace {

using hdf5::Hid;

void drop_summary(const hdf5::CheckedWriter& w, hid_t file) {
  if (H5Lexists(file, "summary", H5P_DEFAULT) > 0)
    w.check(H5Ldelete(file, "summary", H5P_DEFAULT), "remove /summary");
}

}  // namespace

void write_run_summary(const std::filesystem::path& h5, const std::vector<SummaryGroup>& groups) {
  const hdf5::QuietHdf5Errors quiet;
  const hdf5::CheckedWriter w{h5.string() + ": summary"};
  Hid file = w.checked(H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "open file");
  drop_summary(w, file);
  if (groups.empty()) return;
  Hid top = w.checked(H5Gcreate2(file, "summary", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                      "create /summary");
  // the quantities in the order of the registry, for readers that list them (h5py does)
  Hid order = w.checked(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "create property list");
  w.check(H5Pset_link_creation_order(order, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
          "track creation order");
  for (const SummaryGroup& g : groups) {
    Hid group = w.checked(H5Gcreate2(top, g.name.c_str(), H5P_DEFAULT, order, H5P_DEFAULT),
                          H5Gclose, "create /summary/" + g.name);
    w.write_string_attribute(group, "probe_type", g.kind);
    for (const auto& [key, value] : g.attributes)
      w.write_string_attribute(group, key.c_str(), value);
    for (const SummaryValue& v : g.values) {
      const std::string what = "/summary/" + g.name + "/" + v.name;
      const bool integer = v.type == NumberType::kInt64;
      if (v.width > 0) {  // a table: (rows) or (rows, width) doubles
        const hsize_t dims[2] = {hsize_t(v.rows), hsize_t(v.width)};
        Hid space = w.checked(H5Screate_simple(v.width == 1 ? 1 : 2, dims, nullptr), H5Sclose,
                              "create dataspace");
        Hid set = w.checked(H5Dcreate2(group, v.name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                       H5P_DEFAULT, H5P_DEFAULT),
                            H5Dclose, "create " + what);
        if (!v.array.empty())
          w.check(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.array.data()),
                  "write " + what);
        w.write_string_attribute(set, "unit", v.unit);
        w.write_string_attribute(set, "description", v.description);
        continue;
      }
      Hid space = w.checked(H5Screate(H5S_SCALAR), H5Sclose, "create dataspace");
      Hid set =
          w.checked(H5Dcreate2(group, v.name.c_str(), integer ? H5T_STD_I64LE : H5T_IEEE_F64LE,
                               space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    H5Dclose, "create " + what);
      const std::int64_t count = std::int64_t(v.value);
      w.check(integer ? H5Dwrite(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &count)
                      : H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v.value),
              "write " + what);
      w.write_string_attribute(set, "unit", v.unit);
      w.write_string_attribute(set, "description", v.description);
    }
  }
  w.check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush");
}

void write_summary_table_csv(const std::filesystem::path& path, const SummaryGroup& group) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error(tmp.string() + ": cannot write");
    f.precision(17);
    std::size_t rows = 0;
    bool first = true;
    const char* axis[] = {"_x", "_y", "_z", "_w"};
    for (const SummaryValue& v : group.values) {
      if (v.width <= 0) continue;
      rows = v.rows;
      for (int c = 0; c < v.width; ++c) {
        f << (first ? "" : ",") << v.name << (v.width > 1 ? axis[c] : "") << " [" << v.unit << "]";
        first = false;
      }
    }
    f << "\n";
    for (std::size_t r = 0; r < rows; ++r) {
      first = true;
      for (const SummaryValue& v : group.values) {
        if (v.width <= 0) continue;
        for (int c = 0; c < v.width; ++c) {
          f << (first ? "" : ",") << v.array[r * std::size_t(v.width) + std::size_t(c)];
          first = false;
        }
      }
      f << "\n";
    }
    f.flush();
    if (!f) throw std::runtime_error(tmp.string() + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

void remove_run_summary(const std::filesystem::path& h5) {
  std::error_code ec;
  if (!std::filesystem::exists(h5, ec)) return;
  const hdf5::QuietHdf5Errors quiet;
  const hdf5::CheckedWriter w{h5.string() + ": summary"};
  const hid_t id = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (id < 0) return;  // not a file we can open: RunOutput says why
  Hid file(id, H5Fclose);
  drop_summary(w, file);
}

}  // namespace regolith
