// A run's summary: the numbers a probe computes over the whole run (sim/touchdown.hpp), written
// into the run file once the run has ended and RunOutput has closed it, as
// /summary/NAME/QUANTITY, one scalar dataset per quantity with its `unit` and `description`
// attributes (docs/output.md). Outside RunOutput because SWMR writing cannot create objects
// after the file is set up, and a summary exists only at the end.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "run_output.hpp"

namespace regolith {

struct SummaryValue {
  std::string name;                        // dataset name, e.g. "peak_ground_force"
  std::string unit;                        // SI; "1" for a count
  std::string description;                 // one line
  NumberType type = NumberType::kFloat64;  // kFloat64 or kInt64
  double value = 0;                        // an integer count exactly (< 2^53)
  // width > 0: instead of `value`, a table of `rows` rows of `width` numbers (shape (rows) for
  // width 1, (rows, width) else), row by row in `array` (a bounce probe's value per phase)
  int width = 0;
  std::size_t rows = 0;
  std::vector<double> array;
};

// One probe's summary: /summary/NAME, its `probe_type` attribute `kind`, and string attributes
// naming what it looked at (a touchdown probe's `head`, `spacecraft`, `joint`).
struct SummaryGroup {
  std::string name;
  std::string kind;  // e.g. "touchdown"
  std::vector<SummaryValue> values;
  std::vector<std::pair<std::string, std::string>> attributes;
};

// Writes the groups into the closed run file `h5`, replacing the /summary of an earlier attempt
// (a restart continuing the file). Throws std::runtime_error naming the file on failure.
void write_run_summary(const std::filesystem::path& h5, const std::vector<SummaryGroup>& groups);
// Writes a group's tables (the values with width > 0, each of the same rows) as CSV: a header
// "NAME [UNIT]" per column (NAME_x, NAME_y, NAME_z for width 3), one line per row; written to
// PATH.tmp and renamed, so a crash leaves no partial file. Throws std::runtime_error on failure.
void write_summary_table_csv(const std::filesystem::path& path, const SummaryGroup& group);
// Removes /summary from `h5`, if the file and the group exist: a restart that continues a file
// drops the earlier attempt's summary until it writes its own.
void remove_run_summary(const std::filesystem::path& h5);

}  // namespace regolith
