// The run file: one HDF5 file per run holding snapshots, the time series and the resolved
// scenario, an XDMF file beside it for ParaView, and the time series again as CSV.
// Layout and units: docs/output.md. The file is written in HDF5's single-writer/multiple-reader
// (SWMR) mode and flushed after every snapshot, so a crash leaves a readable file that ends at
// the last flush, and Python can read it while the run goes on.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "../granular/particles.hpp"

namespace regolith {

// How the numbers of a dataset are stored.
enum class NumberType { kFloat64, kInt64, kUInt16, kInt32 };

// The values of one per-grain field: `grains` groups of `width` packed numbers of its type.
struct FieldView {
  const void* data = nullptr;
  std::size_t grains = 0;
};

// One per-grain field of the run file. A constant field is written once, when the file is
// created, as /grains/NAME, (N) or (N,3); a sampled one with every snapshot, as /snapshots/NAME,
// (S,N) or (S,N,3). Grains are rows in ascending id order (Particles::id), whatever their slots:
// row k of every dataset is the same grain, also after the simulation re-sorts its grains. The XDMF
// file shows each as an attribute of the grains, except the sampled field `position`, which is
// their geometry and must be there. The fields of a run are the grain recorders of
// src/sim/recorders.cpp (`grain_fields()`).
struct GrainField {
  std::string name;  // e.g. "radius", "position"
  std::string unit;  // e.g. "m"
  int width = 1;     // 1 or 3
  NumberType type = NumberType::kFloat64;
  bool every_snapshot = false;
  std::string description;                        // one line, stored as an attribute
  FieldView (*view)(const Particles&) = nullptr;  // the field's values in a set of grains
};

// One column of the time series: a scalar (width 1), a vector (width 3) or a quaternion
// (width 4: w, x, y, z).
struct TimeSeriesColumn {
  std::string name;         // e.g. "kinetic_energy", "wall_force/floor"
  std::string unit;         // e.g. "J", "N"
  int width = 1;            // 1, 3 or 4
  std::string description;  // one line, stored as an attribute
  // kInt64 for a count (contacts): stored as int64 in HDF5, printed without a decimal point in
  // the CSV; the row's values still arrive as doubles (exact for counts below 2^53)
  NumberType type = NumberType::kFloat64;
};

// The samples of one sensor at its own rate: a group /sensors/NAME of extensible datasets (time,
// step and one per column, each with its unit) and the file DIR/NAME_imu.csv (with
// --restart-new-file, DIR/NAME_imu_from_step_N.csv) with the same columns; a continued run file
// drops the samples after the restart step and writes the CSV again from those kept. The columns of
// a sensor are the sensor recorders of src/sim/recorders.cpp.
struct SensorStream {
  std::string name;  // the sensor's name: no '/' or ':'
  std::vector<TimeSeriesColumn> columns;
  std::string csv_suffix;  // appended to NAME_imu before .csv (a restart's "_from_step_N")
};

// A wall's surface as triangles, shown beside the grains (walls/wall_surface.hpp: a mesh wall's
// own triangles, or an analytic wall's triangulated): its triangles are written once, its
// vertices with every snapshot, so ParaView and `regolith render` show it moving with its body.
struct OutputMesh {
  std::string name;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from the grains
  std::size_t vertex_count = 0;
  std::string shape = "mesh";  // the wall's shape: mesh, plane, rectangle, axisymmetric, shell
  bool one_sided = false;      // the grains live on the counter-clockwise side only
};

// One grain-body contact, for the per-contact record (`output.body_contacts`).
struct OutputContact {
  std::int32_t body;      // index into the names given to the constructor
  std::int64_t grain_id;  // user-visible grain id
  Vec3 point;             // m
  Vec3 normal;            // unit, from the grain towards the body
  Vec3 force;             // N, on the body
  double overlap;         // m
};

class RunOutput {
 public:
  // Creates DIR (if needed), DIR/STEM.h5, DIR/STEM.xdmf and DIR/STEM_timeseries.csv.
  // The constant fields among `fields` are taken from `grains` now; every later snapshot must
  // have the same grains (the same ids, in any slots). Throws std::invalid_argument if two
  // grains share an id.
  //
  // With `continue_after_step` >= 0 (a restart from that step) and DIR/STEM.h5 present, the run
  // goes on in that file instead: snapshots, time-series rows and contacts of later steps (an
  // earlier attempt's) are dropped, the CSV file is written again from the rows kept and the
  // XDMF file from the snapshots kept, and what follows is appended. A file the run killed is
  // opened too (SWMR leaves it consistent). Throws std::invalid_argument if the file holds other
  // grains, fields, columns, meshes or contact records than these.
  RunOutput(const std::filesystem::path& dir, const std::string& stem,
            const std::string& resolved_scenario_toml,
            const std::vector<std::string>& material_names, const Particles& grains,
            std::vector<GrainField> fields, std::vector<TimeSeriesColumn> columns,
            std::vector<OutputMesh> meshes = {}, std::vector<std::string> contact_bodies = {},
            std::vector<SensorStream> sensors = {}, std::int64_t continue_after_step = -1);
  ~RunOutput();
  RunOutput(const RunOutput&) = delete;
  RunOutput& operator=(const RunOutput&) = delete;

  // Appends a snapshot (the sampled fields of every grain; the vertices of every mesh, in the
  // order given to the constructor, in world coordinates) and flushes the file.
  void write_snapshot(double time_s, std::int64_t step, const Particles& grains,
                      const std::vector<std::vector<Vec3>>& mesh_vertices = {});
  // Appends the contacts of one step to /contacts (only if the constructor was given
  // contact_bodies), each row stamped with the time and step.
  void write_contacts(double time_s, std::int64_t step, const std::vector<OutputContact>& c);
  // Appends one row: `values` holds the columns in order, vectors as 3 consecutive numbers,
  // quaternions as 4.
  void append_row(double time_s, std::int64_t step, const std::vector<double>& values);
  // Appends one sample of sensor `sensor` (index into the constructor's `sensors`), its columns
  // in order as append_row's.
  void append_sensor_row(std::size_t sensor, double time_s, std::int64_t step,
                         const std::vector<double>& values);
  // Flushes HDF5 and CSV (rows are also flushed on every snapshot and on close).
  void flush();

  // Whether an existing file was continued (see the constructor).
  bool continued() const;
  // Step of the last snapshot in the file, -1 if none; of the last time-series row given.
  std::int64_t last_snapshot_step() const;
  std::int64_t last_row_step() const;

  std::filesystem::path h5_path() const;
  std::filesystem::path xdmf_path() const;
  std::filesystem::path csv_path() const;
  std::filesystem::path sensor_csv_path(std::size_t sensor) const;  // DIR/NAME_imu[suffix].csv

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace regolith
