// The CLI's commands. Each returns the process exit code.
#pragma once

#include <string>
#include <vector>

namespace regolith {

struct RunOptions {
  std::string scenario;
  std::string out_dir = "out";
  std::vector<std::string> overrides;
  std::string restart;  // checkpoint to continue from
  bool profile = false;
  int threads = 0;  // 0 = the scenario's
};

int command_run(const RunOptions& o);
int command_validate(const std::string& scenario, const std::vector<std::string>& overrides);

struct BenchOptions {
  std::size_t grains = 20000;
  int threads = 1;
  int steps = 2000;
  std::string bed_cache = "out/bench";
  bool mesh = false;  // the container as one ~10,000-triangle mesh instead of five planes
};
int command_bench(const BenchOptions& o);

}  // namespace regolith
