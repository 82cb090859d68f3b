// `regolith export-bed`: a scenario's grains as a CSV table or a LAMMPS data file
// (src/io/grain_file.hpp), so that LAMMPS, LIGGGHTS or another regolith scenario
// (`grains.file`) can start from the same bed. Without --checkpoint these are the grains a run
// of the scenario starts from, after the normal set-up (the bed settled or loaded from its saved
// file, file, checkpoint and listed grains); with it, that checkpoint's grains (a run's
// NAME_checkpoint.h5, i.e. its last state, or a saved bed), named by the scenario's materials.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/grain_file.hpp"
#include "io/scenario_reader.hpp"
#include "sim/setup.hpp"

namespace regolith {

namespace {

int export_bed(const ExportOptions& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(o.out, ec))
    throw InputError(o.out + ": is a folder; give the grain file to write (OUT.csv or OUT.data)");
  check_grain_file_name(o.out);  // before a bed settles for minutes
  prepare_output_folder(fs::absolute(o.out).parent_path(), "the folder of " + o.out);
  Scenario s = load_scenario(o.scenario, o.overrides);
  std::vector<std::string> names;
  for (const Material& m : s.materials) names.push_back(m.name);
  Particles grains;
  std::string from;
  if (!o.checkpoint.empty()) {
    grains = read_checkpoint(o.checkpoint).particles;
    for (std::uint16_t m : grains.material)
      if (m >= names.size())
        throw InputError(o.checkpoint, "", "",
                         "the checkpoint's grains use material #" + std::to_string(m) +
                             " but the scenario defines only " + std::to_string(names.size()) +
                             " (materials are numbered in alphabetical order of their names)");
    from = "checkpoint " + o.checkpoint;
  } else {
    const int threads = o.threads > 0 ? o.threads : s.threads;
    BedProgress settle_line(s.bed);
    const Setup setup = build_setup(
        s, threads,
        [&](SettlePhase phase, double t, double bound, long long step, double ke, double thr) {
          if (const int signal = interrupt_signal()) {
            settle_line.finish();
            throw Interrupted{signal, {}};
          }
          settle_line.update(phase, t, bound, step, ke, thr);
        });
    settle_line.finish();
    grains = setup.sim->grains;
    from = "the start of " + s.path.string();
  }
  // in ascending id order, as the run file (slots are the run's memory order): a file read back
  // numbers its grains by line, so they get their ids back
  std::vector<std::uint32_t> by_id(grains.size());
  for (std::size_t k = 0; k < by_id.size(); ++k) by_id[k] = std::uint32_t(k);
  std::stable_sort(by_id.begin(), by_id.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return grains.id[a] < grains.id[b]; });
  grains.permute(by_id);
  const fs::path out = fs::absolute(o.out);
  fs::create_directories(out.parent_path());
  write_grain_file(o.out, grains, names, s.box);
  std::cout << "wrote " << grains.size() << " grains (" << from << ") to " << o.out << "\n";
  return 0;
}

}  // namespace

int command_export_bed(const ExportOptions& o) {
  const InterruptHandlers interrupts;  // SIGINT, SIGTERM: a settling bed is saved, then resumed
  try {
    return export_bed(o);
  } catch (const Interrupted& i) {
    report_interrupted_settling(i);
    return 128 + i.signal;
  }
}

}  // namespace regolith
