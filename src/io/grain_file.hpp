// Grains in plain files, to share one bed between regolith, LAMMPS and LIGGGHTS: a LAMMPS data
// file of atom_style sphere (`.data`) or a CSV table with a header row (`.csv`). Both hold SI
// values (m, kg/m^3, m/s, rad/s), one grain per line. docs/scenarios.md (`grains.file`) gives the
// formats; `regolith export-bed` writes them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "../core/types.hpp"
#include "../granular/pair_geometry.hpp"
#include "../granular/particles.hpp"

namespace regolith {

// One grain as the file gives it; materials are resolved by the scenario (names or types).
struct FileGrain {
  std::int64_t id = 0;  // LAMMPS atom-ID, the CSV `id` column, or the data row's number from 1
  Vec3 position = Vec3::Zero();  // m
  Vec3 velocity = Vec3::Zero();  // m/s
  Vec3 spin = Vec3::Zero();      // rad/s
  double radius = 0;             // m
  double density = 0;            // kg/m^3
  std::string material;          // CSV `material` column; empty without one
  int type = 0;                  // LAMMPS atom type (1..atom types); 0 for a CSV file
  std::size_t line = 0;          // line of the file (from 1), for messages
};

struct GrainFile {
  enum class Format { kCsv, kLammpsData };
  Format format = Format::kCsv;
  std::vector<FileGrain> grains;     // in the order of the file's lines
  bool has_material_column = false;  // CSV only
  int atom_types = 0;                // LAMMPS: the header's "N atom types"
};

// Reads `.csv` or `.data` (by the extension). Throws InputError naming the file and, for a bad
// value, the line and column: a missing file, an unknown extension, a missing or unknown column,
// a value that is not a number or not finite, a radius (diameter) or density <= 0, a line with
// the wrong number of fields, a count that differs from the header's, duplicate ids, a file of
// another atom style or of LAMMPS units other than si. LAMMPS image flags unwrap the positions
// with the file's box (its lengths and tilt factors).
GrainFile read_grain_file(const std::filesystem::path& path);

// Throws InputError unless the name ends in .csv or .data.
void check_grain_file_name(const std::filesystem::path& path);

// Writes every grain of `grains` with the same columns in either format (by the extension):
// id, position, radius (LAMMPS: diameter), density, velocity and spin, each number with %.17g so
// that read_grain_file gets back the same doubles; the density is chosen so that density x 4/3
// pi r^3 gives back the grain's mass exactly. CSV: the material by name
// (`material_names[grains.material[i]]`), ids as in `grains.id`. LAMMPS: atom type = material
// number + 1, atom-ID = id + 1 (LAMMPS ids start at 1), the type names in a header comment, the
// box the grains' extent, or along the axes of a periodic `box` its bounds, with the grains
// wrapped into it (image flags 0; a comment names the periodic axes for LAMMPS' `boundary`).
// The file is written to PATH.tmp and renamed.
void write_grain_file(const std::filesystem::path& path, const Particles& grains,
                      const std::vector<std::string>& material_names, const PeriodicBox& box = {});

}  // namespace regolith
