// [[bodies]] clearance (docs/scenarios.md): once the bed has settled, a free body is moved along z
// so that its lowest point lies `clearance` above the bed surface under it, the mean top of the
// 10 highest bed grains within its walls' reach; where one grain under it stands more than the
// clearance above that surface (a boulder settled with the bed, or a bead on top of the others),
// above that grain's top instead, so that the body does not start inside it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "../support/scenario_file.hpp"
#include "../support/small_glass_bed.hpp"
#include "io/scenario_reader.hpp"
#include "sim/setup.hpp"

namespace regolith {
namespace {

// Every `from` in `text` replaced by `to`; throws if there is none (the shared bed changed).
void replace_all(std::string& text, const std::string& from, const std::string& to) {
  std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("no '" + from + "' in the scenario");
  for (; at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

// The small glass bed (tests/support/small_glass_bed.hpp, settled on 0.04 k_n) widened: 500
// beads of 1 mm in a cylinder of 12 mm radius (~1 cm deep), filled from 5 cm; a 3 mm disk (a
// flat body: its lowest point is its centre) above the middle, and optionally a fixed bead of
// 5 mm radius settled with the bed at its middle, its centre 8 mm up (its top 13 mm up).
std::string scenario(bool boulder) {
  std::string s = testing::kSmallGlassBed;
  replace_all(s, "radius = 0.008", "radius = 0.012");    // the side wall and the region
  replace_all(s, "height = 0.06 }", "height = 0.05 }");  // the region
  replace_all(s, "count = 300", "count = 500");
  replace_all(s, "seed = 3", "seed = 5");
  s += R"(
[[walls]]
name = "plate"
type = "disk"
center = [0.0, 0.0, 0.05]
radius = 0.003
material = "glass"
body = "plate"
[[bodies]]
name = "plate"
mass = 1e-4
centre_of_mass = [0.0, 0.0, 0.05]
principal_moments = [2.25e-10, 2.25e-10, 4.5e-10]
clearance = 0.001
)";
  if (boulder)
    s += R"(
[[grains.list]]
name = "boulder"
position = [0.0, 0.0, 0.008]
radius = 0.005
material = "glass"
fixed = true
with_bed = true
)";
  return s;
}

struct Placed {
  double body_low = 0;  // m, the plate's height (its lowest point) at t = 0
  double surface = 0;   // m, the mean top of the 10 highest bed grains within 3 mm of the axis
  double highest = 0;   // m, the highest top among them
};

Placed place(bool boulder) {
  Scenario s = load_scenario(
      testing::ScenarioFile(boulder ? "clearance_boulder" : "clearance_flat", scenario(boulder)),
      {});
  Setup setup = build_setup(s, 1, {});
  Placed out;
  out.body_low = setup.sim->bodies()->com(0).z();
  const Particles& p = setup.sim->grains;
  std::vector<double> tops;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::hypot(p.position[i].x(), p.position[i].y()) < 0.003)
      tops.push_back(p.position[i].z() + p.radius[i]);
  std::sort(tops.begin(), tops.end(), std::greater<double>());
  tops.resize(std::min<std::size_t>(10, tops.size()));
  for (double t : tops) out.surface += t / tops.size();
  out.highest = tops.front();
  return out;
}

// Without a boulder: the surface, or the top of a bead standing more than the clearance above it.
TEST(BodyClearance, LowestPointIsTheClearanceAboveTheSurfaceOrAProudGrain) {
  const Placed p = place(false);
  const double base = p.highest > p.surface + 0.001 ? p.highest : p.surface;
  EXPECT_NEAR(p.body_low, base + 0.001, 1e-12);
  EXPECT_GE(p.body_low, p.highest + 0.001 - 1e-12);  // above every bead under it
}

TEST(BodyClearance, ABoulderSettledWithTheBedRaisesTheBodyAboveItsTop) {
  const Placed p = place(true);
  EXPECT_NEAR(p.highest, 0.008 + 0.005, 1e-12);  // the fixed boulder's top
  EXPECT_GT(p.highest, p.surface + 0.001);       // it stands proud of the bed's mean top
  EXPECT_NEAR(p.body_low, 0.013 + 0.001, 1e-12);
}

}  // namespace
}  // namespace regolith
