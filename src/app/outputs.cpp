// `regolith outputs`: every registered recorder (name, unit, shape, source, sampling), as the
// Markdown table that docs/output.md carries (a test checks that it does).
#include <iostream>

#include "app/commands.hpp"
#include "sim/recorders.hpp"

namespace regolith {

int command_outputs() {
  std::cout << output_table();
  return 0;
}

}  // namespace regolith
