#include "io/grain_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <string_view>

#include "core/error.hpp"

namespace regolith {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw InputError(path.string(), "", "", what);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::vector<std::string> split_whitespace(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// A cell of a CSV row: trimmed, and without the quotes a spreadsheet may put around text.
std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = s.find(',', start);
    std::string cell =
        trim(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"')
      cell = cell.substr(1, cell.size() - 2);
    out.push_back(cell);
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

// "line 4, column 5 (radius)": where a value sits, for messages.
std::string where(std::size_t line, std::size_t column, const std::string& name) {
  return "line " + std::to_string(line) + ", column " + std::to_string(column) + " (" + name + ")";
}

bool is_number(const std::string& text) {
  if (text.empty()) return false;
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

double parse_number(const fs::path& path, const std::string& text, std::size_t line,
                    std::size_t column, const std::string& name) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    fail(path, where(line, column, name) + ": \"" + text + "\" is not a number");
  if (!std::isfinite(v) || errno == ERANGE)
    fail(path, where(line, column, name) + " = " + text + ": must be a finite number");
  return v;
}

std::int64_t parse_integer(const fs::path& path, const std::string& text, std::size_t line,
                           std::size_t column, const std::string& name) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
    fail(path, where(line, column, name) + ": \"" + text + "\" is not an integer");
  return v;
}

void require_positive(const fs::path& path, double v, const std::string& text, std::size_t line,
                      std::size_t column, const std::string& name, const std::string& unit) {
  if (!(v > 0))
    fail(path, where(line, column, name) + " = " + text + ": must be > 0 (" + unit + ")");
}

// Ids must be unique: the LAMMPS Velocities section refers to them, and a repeated id is
// almost always a grain written twice. Checked once all ids are read, on a sorted copy (16 bytes
// a grain, where a std::map took some 64), reporting the repeat that comes first in the file.
struct IdLine {
  std::int64_t id;
  std::size_t line;
};
void check_unique_ids(const fs::path& path, std::vector<IdLine> ids, std::size_t column,
                      const std::string& name) {
  std::sort(ids.begin(), ids.end(), [](const IdLine& a, const IdLine& b) {
    return a.id < b.id || (a.id == b.id && a.line < b.line);
  });
  const IdLine* first = nullptr;  // the first line of the earliest repeat
  std::size_t repeat_line = 0;
  for (std::size_t k = 1; k < ids.size(); ++k)
    if (ids[k].id == ids[k - 1].id && (repeat_line == 0 || ids[k].line < repeat_line)) {
      std::size_t f = k - 1;
      while (f > 0 && ids[f - 1].id == ids[k].id) --f;
      first = &ids[f];
      repeat_line = ids[k].line;
    }
  if (first)
    fail(path, where(repeat_line, column, name) + " = " + std::to_string(first->id) +
                   ": duplicate id (first on line " + std::to_string(first->line) + ")");
}

// ---- CSV ----------------------------------------------------------------------------------

enum CsvColumn { kId, kX, kY, kZ, kRadius, kDensity, kVx, kVy, kVz, kWx, kWy, kWz, kMaterial, kN };
const char* const kCsvNames[kN] = {"id", "x",  "y",  "z",  "radius", "density", "vx",
                                   "vy", "vz", "wx", "wy", "wz",     "material"};

GrainFile read_csv(const fs::path& path, std::istream& in) {
  GrainFile out;
  out.format = GrainFile::Format::kCsv;
  int column[kN];
  std::fill(column, column + kN, -1);
  std::size_t columns = 0, header_line = 0, n = 0;
  std::vector<IdLine> ids;
  std::size_t id_column = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++n;
    const std::string text = trim(raw);
    if (text.empty() || text[0] == '#') continue;  // blank lines and comment lines
    const std::vector<std::string> cells = split_commas(text);
    if (header_line == 0) {
      header_line = n;
      columns = cells.size();
      std::string known;
      for (const char* k : kCsvNames) known += (known.empty() ? "" : ", ") + std::string(k);
      for (std::size_t c = 0; c < cells.size(); ++c) {
        std::string name = cells[c];
        std::transform(name.begin(), name.end(), name.begin(),
                       [](unsigned char ch) { return char(std::tolower(ch)); });
        const auto k = std::find(kCsvNames, kCsvNames + kN, name) - kCsvNames;
        if (k == kN)
          fail(path, "line " + std::to_string(n) + ", column " + std::to_string(c + 1) +
                         ": unknown column \"" + cells[c] + "\" in the header (known: " + known +
                         ")");
        if (column[k] >= 0)
          fail(path, "line " + std::to_string(n) + ", column " + std::to_string(c + 1) +
                         ": column \"" + name + "\" appears twice in the header");
        column[k] = int(c);
      }
      for (int k : {kX, kY, kZ, kRadius, kDensity})
        if (column[k] < 0)
          fail(path, "line " + std::to_string(n) + ": the header has no column \"" + kCsvNames[k] +
                         "\" (required: x, y, z, radius, density)");
      for (int first : {kVx, kWx}) {
        const int given =
            (column[first] >= 0) + (column[first + 1] >= 0) + (column[first + 2] >= 0);
        if (given != 0 && given != 3)
          fail(path, "line " + std::to_string(n) + ": columns " + kCsvNames[first] + ", " +
                         kCsvNames[first + 1] + ", " + kCsvNames[first + 2] +
                         " come together; the header has only some of them");
      }
      out.has_material_column = column[kMaterial] >= 0;
      continue;
    }
    if (cells.size() != columns)
      fail(path, "line " + std::to_string(n) + ": " + std::to_string(cells.size()) +
                     " fields, but the header (line " + std::to_string(header_line) + ") names " +
                     std::to_string(columns) + " columns");
    auto cell = [&](int k) -> const std::string& { return cells[std::size_t(column[k])]; };
    auto number = [&](int k) {
      return parse_number(path, cell(k), n, std::size_t(column[k]) + 1, kCsvNames[k]);
    };
    FileGrain g;
    g.line = n;
    g.position = Vec3(number(kX), number(kY), number(kZ));
    g.radius = number(kRadius);
    require_positive(path, g.radius, cell(kRadius), n, std::size_t(column[kRadius]) + 1, "radius",
                     "m");
    g.density = number(kDensity);
    require_positive(path, g.density, cell(kDensity), n, std::size_t(column[kDensity]) + 1,
                     "density", "kg/m^3");
    if (column[kVx] >= 0) g.velocity = Vec3(number(kVx), number(kVy), number(kVz));
    if (column[kWx] >= 0) g.spin = Vec3(number(kWx), number(kWy), number(kWz));
    if (out.has_material_column) {
      g.material = cell(kMaterial);
      if (g.material.empty())
        fail(path, where(n, std::size_t(column[kMaterial]) + 1, "material") +
                       ": empty; give a name from [materials]");
    }
    if (column[kId] >= 0) {
      const std::size_t c = std::size_t(column[kId]) + 1;
      g.id = parse_integer(path, cell(kId), n, c, "id");
      ids.push_back({g.id, n});
      id_column = c;
    } else {
      g.id = std::int64_t(out.grains.size()) + 1;
    }
    out.grains.push_back(std::move(g));
  }
  check_unique_ids(path, std::move(ids), id_column, "id");
  if (header_line == 0)
    fail(path,
         "the file is empty: a CSV of grains starts with a header row naming its columns "
         "(x, y, z, radius, density, and optionally vx, vy, vz, wx, wy, wz, material, id)");
  if (out.grains.empty())
    fail(path, "no grains: the header (line " + std::to_string(header_line) +
                   ") is followed by no data rows");
  return out;
}

// ---- LAMMPS data file ---------------------------------------------------------------------

// The text before a '#' comment.
std::string content_of(std::string_view line) {
  return trim(std::string(line.substr(0, line.find('#'))));
}

std::string comment_of(std::string_view line) {
  const auto hash = line.find('#');
  return hash == std::string::npos ? "" : trim(std::string(line.substr(hash + 1)));
}

bool starts_with_digit(const std::string& s) {
  return !s.empty() && (std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '-' ||
                        s[0] == '+' || s[0] == '.');
}

struct LammpsHeader {
  std::int64_t atoms = -1;
  std::int64_t atom_types = -1;
  // the box, for image flags: LAMMPS' defaults when a line is missing (read_data: -0.5 0.5 along
  // each axis, no tilt)
  double lo[3] = {-0.5, -0.5, -0.5}, hi[3] = {0.5, 0.5, 0.5};
  double xy = 0, xz = 0, yz = 0;  // tilt factors of a restricted triclinic box
};

// One header line "values keyword": the keywords of read_data, those that do not concern
// spherical grains accepted when they are zero (topology counts) or irrelevant (box, types of
// bonds).
void read_header_line(const fs::path& path, std::size_t line,
                      const std::vector<std::string>& values, const std::string& keyword,
                      LammpsHeader& h) {
  const std::string at = "line " + std::to_string(line) + ": ";
  auto expect = [&](std::size_t count) {
    if (values.size() != count)
      fail(path, at + "'" + keyword + "' takes " + std::to_string(count) + " value" +
                     (count > 1 ? "s" : "") + ", this line has " + std::to_string(values.size()));
  };
  auto count_value = [&]() {
    expect(1);
    const std::int64_t v = parse_integer(path, values[0], line, 1, keyword);
    if (v < 0) fail(path, at + "'" + keyword + "' = " + values[0] + ": must be >= 0");
    return v;
  };
  if (keyword == "atoms") {
    h.atoms = count_value();
  } else if (keyword == "atom types") {
    h.atom_types = count_value();
  } else if (keyword == "xlo xhi" || keyword == "ylo yhi" || keyword == "zlo zhi") {
    // the box: regolith's walls bound the grains; its lengths unwrap positions with image flags
    expect(2);
    const int a = keyword[0] - 'x';
    h.lo[a] = parse_number(path, values[0], line, 1, keyword);
    h.hi[a] = parse_number(path, values[1], line, 2, keyword);
    if (!(h.hi[a] > h.lo[a]))
      fail(path, at + "'" + keyword + "' = " + values[0] + " " + values[1] +
                     ": the upper bound must exceed the lower");
  } else if (keyword == "xy xz yz") {
    expect(3);  // a restricted triclinic box: positions are still Cartesian
    h.xy = parse_number(path, values[0], line, 1, keyword);
    h.xz = parse_number(path, values[1], line, 2, keyword);
    h.yz = parse_number(path, values[2], line, 3, keyword);
  } else if (keyword == "bonds" || keyword == "angles" || keyword == "dihedrals" ||
             keyword == "impropers" || keyword == "ellipsoids" || keyword == "lines" ||
             keyword == "triangles" || keyword == "bodies") {
    if (count_value() != 0)
      fail(path, at + "'" + keyword + "' = " + values[0] +
                     ": regolith reads spherical grains only (atom_style sphere); this must be 0");
  } else if (keyword == "bond types" || keyword == "angle types" || keyword == "dihedral types" ||
             keyword == "improper types" || keyword == "extra bond per atom" ||
             keyword == "extra angle per atom" || keyword == "extra dihedral per atom" ||
             keyword == "extra improper per atom" || keyword == "extra special per atom") {
    count_value();  // no bonds: nothing to do with their types
  } else if (keyword == "avec" || keyword == "bvec" || keyword == "cvec" ||
             keyword == "abc origin") {
    fail(path, at + "a general triclinic box ('" + keyword +
                   "') is not read; write the data file with an orthogonal box");
  } else {
    fail(path, at + "unknown header keyword '" + keyword + "'");
  }
}

GrainFile read_lammps(const fs::path& path, std::istream& in) {
  GrainFile out;
  out.format = GrainFile::Format::kLammpsData;
  // the whole file in one buffer and a view of each line (a std::string a line took ~50% more)
  // (read in one piece of the file's size: growing a string as it reads doubles its peak)
  std::string buffer;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0) {
    buffer.resize(std::size_t(size));
    in.read(buffer.data(), size);
    buffer.resize(std::size_t(in.gcount()));
  } else {
    buffer.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::vector<std::string_view> lines;
  for (std::size_t b = 0; b < buffer.size();) {
    const std::size_t e = std::min(buffer.find('\n', b), buffer.size());
    lines.emplace_back(buffer.data() + b, e - b);
    b = e + 1;
  }
  if (lines.empty()) fail(path, "the file is empty");
  // Line 1 is a title that read_data skips; write_data puts "units = STYLE" into it.
  if (const auto u = lines[0].find("units = "); u != std::string::npos) {
    const std::vector<std::string> words = split_whitespace(std::string(lines[0].substr(u + 8)));
    const std::string units = words.empty() ? "" : words.front();
    if (units != "si" && units != "si,")
      fail(path, "line 1: the file was written in LAMMPS units '" + units +
                     "'; regolith reads SI values (units si: m, kg/m^3, m/s, rad/s)");
  }
  LammpsHeader h;
  std::size_t i = 1;  // index into lines; the line number is i + 1
  for (; i < lines.size(); ++i) {
    const std::string text = content_of(lines[i]);
    if (text.empty()) continue;
    const std::vector<std::string> words = split_whitespace(text);
    std::size_t nv = 0;
    while (nv < words.size() && is_number(words[nv])) ++nv;
    if (nv == 0) break;  // a section keyword: the body begins
    std::string keyword;
    for (std::size_t k = nv; k < words.size(); ++k)
      keyword += (keyword.empty() ? "" : " ") + words[k];
    read_header_line(path, i + 1, {words.begin(), words.begin() + long(nv)}, keyword, h);
  }
  if (h.atoms < 0) fail(path, "the header has no 'N atoms' line");
  if (h.atoms == 0) fail(path, "no grains: the header says 0 atoms");
  if (h.atom_types < 1) fail(path, "the header has no 'N atom types' line (N >= 1)");
  out.atom_types = int(h.atom_types);

  std::vector<std::pair<std::int64_t, std::size_t>> slot_of;  // (atom-ID, index into out.grains)
  std::size_t atoms_line = 0, velocities_line = 0;
  while (i < lines.size()) {
    const std::string name = content_of(lines[i]);
    if (name.empty()) {
      ++i;
      continue;
    }
    const std::size_t keyword_line = i + 1;
    const std::string at = "line " + std::to_string(keyword_line) + ": ";
    if (starts_with_digit(name))
      fail(path, at + "a line of numbers outside any section (a section's lines end at the "
                      "first blank line; is the count in the header right?)");
    // read_data skips the line after a section keyword: it must be blank here, or a grain would
    // be lost silently
    ++i;
    if (i < lines.size() && !content_of(lines[i]).empty())
      fail(path, "line " + std::to_string(i + 1) + ": the line after the section keyword '" + name +
                     "' (line " + std::to_string(keyword_line) + ") must be blank");
    ++i;
    std::vector<std::size_t> rows;  // indices into lines
    while (i < lines.size()) {
      const std::string text = content_of(lines[i]);
      if (text.empty() || !starts_with_digit(text)) break;
      rows.push_back(i++);
    }
    auto check_count = [&](const char* section) {
      if (std::int64_t(rows.size()) != h.atoms)
        fail(path, at + "the header says " + std::to_string(h.atoms) + " atoms, but the " +
                       section + " section has " + std::to_string(rows.size()) + " lines");
    };
    if (name == "Atoms") {
      if (atoms_line)
        fail(path, at + "a second Atoms section (the first is on line " +
                       std::to_string(atoms_line) + ")");
      atoms_line = keyword_line;
      const std::string style = comment_of(lines[keyword_line - 1]);
      if (!style.empty() && style != "sphere")
        fail(path, at + "the Atoms section is of atom_style '" + style +
                       "'; regolith reads atom_style sphere (id type diameter density x y z)");
      check_count("Atoms");
      out.grains.reserve(rows.size());  // (no regrowth: old and new arrays at once)
      static const char* names[] = {"atom-ID", "atom-type", "diameter", "density", "x",
                                    "y",       "z",         "nx",       "ny",      "nz"};
      for (std::size_t r : rows) {
        const std::size_t line = r + 1;
        const std::vector<std::string> v = split_whitespace(content_of(lines[r]));
        if (v.size() != 7 && v.size() != 10)
          fail(path, "line " + std::to_string(line) + ": " + std::to_string(v.size()) +
                         " values; an Atoms line of atom_style sphere has 7 (atom-ID atom-type "
                         "diameter density x y z) or 10 (and the image flags nx ny nz)");
        auto number = [&](std::size_t c) {
          return parse_number(path, v[c], line, c + 1, names[c]);
        };
        FileGrain g;
        g.line = line;
        g.id = parse_integer(path, v[0], line, 1, names[0]);
        slot_of.emplace_back(g.id, out.grains.size());
        if (!v[1].empty() && std::isalpha(static_cast<unsigned char>(v[1][0])))
          fail(path, where(line, 2, names[1]) + " = " + v[1] +
                         ": a type label; regolith reads numeric atom types");
        const std::int64_t type = parse_integer(path, v[1], line, 2, names[1]);
        if (type < 1 || type > h.atom_types)
          fail(path, where(line, 2, names[1]) + " = " + v[1] + ": must lie in 1.." +
                         std::to_string(h.atom_types) + " (the header's atom types)");
        g.type = int(type);
        const double diameter = number(2);
        if (!(diameter > 0))
          fail(path, where(line, 3, names[2]) + " = " + v[2] +
                         ": must be > 0 (m; a diameter of 0 is a LAMMPS point particle)");
        g.radius = 0.5 * diameter;  // exact: halving a double only changes its exponent
        g.density = number(3);
        require_positive(path, g.density, v[3], line, 4, names[3], "kg/m^3");
        g.position = Vec3(number(4), number(5), number(6));
        if (v.size() == 10) {
          // image flags: the periods of the box the atom has crossed; the unwrapped position is
          // x + nx Lx + ny xy + nz xz, y + ny Ly + nz yz, z + nz Lz (LAMMPS documentation,
          // read_data "image flags" and Howto triclinic; Domain::unmap's convention), which a
          // scenario's [periodic] box wraps again into itself, counting the periods
          double n[3];
          for (int a = 0; a < 3; ++a)
            n[a] = double(parse_integer(path, v[7 + a], line, 8 + a, names[7 + a]));
          Vec3& x = g.position;
          x.x() += n[0] * (h.hi[0] - h.lo[0]) + n[1] * h.xy + n[2] * h.xz;
          x.y() += n[1] * (h.hi[1] - h.lo[1]) + n[2] * h.yz;
          x.z() += n[2] * (h.hi[2] - h.lo[2]);
        }
        out.grains.push_back(std::move(g));
      }
      std::vector<IdLine> ids(out.grains.size());
      for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = {out.grains[k].id, out.grains[k].line};
      check_unique_ids(path, std::move(ids), 1, names[0]);
      std::sort(slot_of.begin(), slot_of.end());
    } else if (name == "Velocities") {
      if (!atoms_line) fail(path, at + "the Velocities section must come after the Atoms section");
      if (velocities_line)
        fail(path, at + "a second Velocities section (the first is on line " +
                       std::to_string(velocities_line) + ")");
      velocities_line = keyword_line;
      check_count("Velocities");
      static const char* names[] = {"atom-ID", "vx", "vy", "vz", "wx", "wy", "wz"};
      std::vector<std::size_t> seen(out.grains.size(), 0);  // the line of each grain's velocity
      for (std::size_t r : rows) {
        const std::size_t line = r + 1;
        const std::vector<std::string> v = split_whitespace(content_of(lines[r]));
        if (v.size() != 7)
          fail(path, "line " + std::to_string(line) + ": " + std::to_string(v.size()) +
                         " values; a Velocities line of atom_style sphere has 7 (atom-ID vx vy vz "
                         "wx wy wz)");
        auto number = [&](std::size_t c) {
          return parse_number(path, v[c], line, c + 1, names[c]);
        };
        const std::int64_t id = parse_integer(path, v[0], line, 1, names[0]);
        const auto it =
            std::lower_bound(slot_of.begin(), slot_of.end(), std::make_pair(id, std::size_t(0)));
        if (it == slot_of.end() || it->first != id)
          fail(path, where(line, 1, names[0]) + " = " + v[0] + ": no atom has this id");
        if (seen[it->second])
          fail(path, where(line, 1, names[0]) + " = " + v[0] + ": duplicate id (first on line " +
                         std::to_string(seen[it->second]) + ")");
        seen[it->second] = line;
        FileGrain& g = out.grains[it->second];
        g.velocity = Vec3(number(1), number(2), number(3));
        g.spin = Vec3(number(4), number(5), number(6));
      }
    } else if (name.size() > 7 && name.compare(name.size() - 7, 7, " Coeffs") == 0) {
      // force-field coefficients: the scenario's materials and contact law take their place
    } else {
      fail(path, at + "section '" + name +
                     "' is not read (regolith reads the Atoms and Velocities sections of "
                     "atom_style sphere and skips force-field Coeffs sections)");
    }
  }
  if (!atoms_line) fail(path, "no Atoms section");
  return out;
}

// The density whose mass, computed as Particles::add computes it, is exactly `mass`: a value of
// 15 significant digits when one does (2500 stays 2500), else the quotient or a double next to it.
double density_for(double mass, double r) {
  auto mass_of = [&](double rho) { return rho * 4.0 / 3.0 * kPi * r * r * r; };
  const double rho = mass / (4.0 / 3.0 * kPi * r * r * r);
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", rho);
  const double round = std::strtod(text, nullptr);
  if (mass_of(round) == mass) return round;
  if (mass_of(rho) == mass) return rho;
  double lo = rho, hi = rho;
  for (int k = 0; k < 8; ++k) {
    lo = std::nextafter(lo, 0.0);
    hi = std::nextafter(hi, std::numeric_limits<double>::infinity());
    if (mass_of(lo) == mass) return lo;
    if (mass_of(hi) == mass) return hi;
  }
  return rho;  // no density reproduces the mass to the last bit (not from Particles::add)
}

void write_csv(std::ostream& f, const Particles& p, const std::vector<std::string>& names) {
  f << "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz,material\n";
  char buf[512];
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 &x = p.position[i], &v = p.velocity[i], &w = p.spin[i];
    std::snprintf(buf, sizeof buf,
                  "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,",
                  static_cast<long long>(p.id[i]), x.x(), x.y(), x.z(), p.radius[i],
                  density_for(p.mass[i], p.radius[i]), v.x(), v.y(), v.z(), w.x(), w.y(), w.z());
    f << buf << names[p.material[i]] << "\n";
  }
}

void write_lammps(std::ostream& f, const Particles& p, const std::vector<std::string>& names,
                  const PeriodicBox& box) {
  std::vector<Vec3> x = p.position;  // wrapped into a periodic box (a grain may stand outside it
  Image ignored;                     // by half a skin between the run's rebuilds)
  for (Vec3& xi : x) box.wrap(xi, ignored);
  Vec3 lo = x[0], hi = x[0];
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = lo.cwiseMin(x[i] - Vec3::Constant(p.radius[i]));
    hi = hi.cwiseMax(x[i] + Vec3::Constant(p.radius[i]));
  }
  for (int a = 0; a < 3; ++a)
    if (box.periodic[a]) {
      lo[a] = box.lo[a];
      hi[a] = box.hi[a];
    }
  char buf[512];
  f << "LAMMPS data file written by regolith " << REGOLITH_VERSION << ": " << p.size()
    << " grains, atom_style sphere, units = si\n\n";
  f << p.size() << " atoms\n" << names.size() << " atom types  #";
  for (std::size_t m = 0; m < names.size(); ++m)
    f << (m ? "," : "") << " " << m + 1 << " = " << names[m];
  f << "\n\n";
  for (int k = 0; k < 3; ++k) {
    static const char* axes[] = {"xlo xhi", "ylo yhi", "zlo zhi"};
    if (box.periodic[k])
      f << "# periodic along "
        << "xyz"[k] << ": the bounds below are the box's\n";
    std::snprintf(buf, sizeof buf, "%.17g %.17g %s\n", lo[k], hi[k], axes[k]);
    f << buf;
  }
  f << "\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& xi = x[i];
    std::snprintf(buf, sizeof buf, "%lld %d %.17g %.17g %.17g %.17g %.17g\n",
                  static_cast<long long>(p.id[i]) + 1, int(p.material[i]) + 1, 2 * p.radius[i],
                  density_for(p.mass[i], p.radius[i]), xi.x(), xi.y(), xi.z());
    f << buf;
  }
  f << "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 &v = p.velocity[i], &w = p.spin[i];
    std::snprintf(buf, sizeof buf, "%lld %.17g %.17g %.17g %.17g %.17g %.17g\n",
                  static_cast<long long>(p.id[i]) + 1, v.x(), v.y(), v.z(), w.x(), w.y(), w.z());
    f << buf;
  }
}

GrainFile::Format format_of(const fs::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".csv") return GrainFile::Format::kCsv;
  if (ext == ".data") return GrainFile::Format::kLammpsData;
  fail(path, "unknown extension \"" + ext +
                 "\": grain files are .csv (a header row naming the columns) or .data (a LAMMPS "
                 "data file, atom_style sphere)");
}

}  // namespace

void check_grain_file_name(const fs::path& path) {
  format_of(path);
}

GrainFile read_grain_file(const fs::path& path) {
  const GrainFile::Format format = format_of(path);
  std::ifstream in(path);
  if (!in) fail(path, "cannot open the file");
  return format == GrainFile::Format::kCsv ? read_csv(path, in) : read_lammps(path, in);
}

void write_grain_file(const fs::path& path, const Particles& grains,
                      const std::vector<std::string>& material_names, const PeriodicBox& box) {
  const GrainFile::Format format = format_of(path);
  if (grains.size() == 0) fail(path, "no grains to write");
  for (std::size_t i = 0; i < grains.size(); ++i)
    if (grains.material[i] >= material_names.size())
      fail(path, "grain " + std::to_string(grains.id[i]) + " has material #" +
                     std::to_string(grains.material[i]) + ", but only " +
                     std::to_string(material_names.size()) + " material names are known");
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
    if (format == GrainFile::Format::kCsv)
      write_csv(f, grains, material_names);
    else
      write_lammps(f, grains, material_names, box);
    f.close();
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

}  // namespace regolith
