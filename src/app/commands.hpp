// The CLI's commands. Each returns the process exit code.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace regolith {

struct RunOptions {
  std::string scenario;
  std::string out_dir = "out";
  std::vector<std::string> overrides;
  std::string restart;            // checkpoint to continue from
  bool restart_new_file = false;  // continue into STEM_from_step_N.* instead of the run's files
  bool allow_changed_scenario = false;  // restart under a scenario other than the checkpoint's
  bool profile = false;
  int threads = 0;  // 0 = the scenario's
};

int command_run(const RunOptions& o);

// Creates `dir` if needed and checks that files can be written in it; an InputError naming
// `option` (e.g. "--out") and the folder otherwise: an existing file, a folder that cannot be
// created or written.
void prepare_output_folder(const std::filesystem::path& dir, const std::string& option);
int command_validate(const std::string& scenario, const std::vector<std::string>& overrides);

struct BenchOptions {
  std::string scenario;  // a bench case (a scenario file); empty = the built-in bed below
  std::vector<std::string> overrides;  // --set, for a case
  std::size_t grains = 20000;
  int threads = 1;
  int steps = 2000;
  int warmup = -1;  // untimed steps first; -1 = 2000 for the built-in bed, 500 for a case
  std::string bed_cache = "out/bench";
  bool mesh = false;  // the container as one ~10,000-triangle mesh instead of five planes
  // each step on the fastest of 1 .. threads (sim/thread_governor.hpp), as a run does; off by
  // default, so that a figure is for the stated thread count
  bool adapt_threads = false;
  // grain-grain contacts one at a time even where the batched kernel applies (an A/B of the two)
  bool scalar_pairs = false;
};
int command_bench(const BenchOptions& o);

struct ExportOptions {
  std::string scenario;
  std::string out;  // OUT.csv or OUT.data
  std::vector<std::string> overrides;
  std::string checkpoint;  // that checkpoint's grains instead of those the scenario starts from
  int threads = 0;         // 0 = the scenario's (for settling a bed)
};
int command_export_bed(const ExportOptions& o);

struct RenderOptions {
  std::string run;             // RUN.h5
  std::optional<double> time;  // s; the snapshot nearest it (default: the last)
  std::string out;             // FILE.png
  int width = 1280, height = 960;
  int samples = 2;                    // rays per pixel along each side (2: 4 rays, smooth edges)
  std::string color = "height";       // height, speed or material
  std::string cut;                    // "", x, y, z, -x, -y, -z
  std::optional<double> cut_at;       // m; default: the middle of the grains along the cut axis
  std::optional<double> azimuth_deg;  // default -60, or facing the cut
  double elevation_deg = 20;
  bool elevation_set = false;
};
// Writes a picture of the run at a snapshot (src/app/render.cpp).
int command_render(const RenderOptions& o);

// Prints the registered contact sub-models as a Markdown table (sub_model_table()).
int command_models();

// Prints the registered recorders as a Markdown table (output_table()).
int command_outputs();

}  // namespace regolith
