// A body's walls are not imaged across the faces of a periodic box (docs/scenarios.md,
// [periodic]): a grain that leaves through one face and comes back through the opposite one
// could land inside a body that reaches across that face (a long MASCOT run on a 0.8 m patch
// stopped with a 200% "overlap": grains had wrapped into the lander). So a run stops, with a
// message naming the body, the face and the reach, as soon as a body that may touch grains
// reaches across a face; a body that stays a grain and its reach inside the faces, or that is
// clear of every grain, runs on.
#include <gtest/gtest.h>

#include <string>

#include "../support/scenario_file.hpp"
#include "core/error.hpp"
#include "io/scenario_reader.hpp"
#include "sim/setup.hpp"
#include "sim/simulation.hpp"

namespace regolith {
namespace {

// MASCOT (its walls reach 0.2345 m from its centre of mass) with its centre of mass at x = x0,
// at height z0, over four grains on the floor of a periodic patch x, y in [-0.4, 0.4].
std::string scenario(double x0, double z0, const std::string& follow = "") {
  return R"(
[simulation]
duration = 0.01
gravity = [0.0, 0.0, -1.5e-4]
[materials.regolith]
preset = "moderate"
[materials.lander]
preset = "aluminium"
[contact]
k_n = 1e4
[timestep]
dt = 1e-5
[periodic]
x = [-0.4, 0.4]
y = [-0.4, 0.4]
)" + follow +
         R"(
[[walls]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
material = "regolith"
)" +
         [] {
           std::string g;
           const double xs[4] = {-0.35, -0.1, 0.1, 0.35};
           for (int k = 0; k < 4; ++k)
             g += "[[grains.list]]\nname = \"g" + std::to_string(k) + "\"\nposition = [" +
                  std::to_string(xs[k]) + ", 0.0, 0.01]\nradius = 0.01\nmaterial = \"regolith\"\n";
           return g;
         }() +
         R"(
[[bodies]]
name = "mascot"
preset = "mascot"
material = "lander"
attitude = "flat"
position = [)" +
         std::to_string(x0) + ", 0.0, " + std::to_string(z0) + R"(]
velocity = [0.0, 0.0, 0.0]
)";
}

// The first 100 steps; the message of the stop, or empty. `box_centre`: the box's centre along
// x after them.
std::string run(double x0, double z0, const std::string& follow = "",
                double* box_centre = nullptr) {
  testing::ScenarioFile f("body_periodic_face", scenario(x0, z0, follow));
  Scenario s = load_scenario(f, {});
  regolith::Setup setup = build_setup(s, 1, {});
  try {
    for (int k = 0; k < 100; ++k) setup.sim->step();
  } catch (const InstabilityError& e) {
    return e.what();
  }
  if (box_centre) {
    const PeriodicBox& box = setup.sim->settings().box;
    *box_centre = 0.5 * (box.lo.x() + box.hi.x());
  }
  return "";
}

TEST(BodyPeriodicFace, ABodyReachingAcrossAFaceNearGrainsStopsTheRun) {
  // 0.20 + 0.2345 + 0.01 (a grain's radius) = 0.4445 > 0.4: across the face x = 0.4
  const std::string m = run(0.20, 0.125);
  EXPECT_NE(m.find("body 'mascot' reaches across the periodic box's face x = 0.4 m"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("not imaged across periodic faces"), std::string::npos) << m;
  EXPECT_NE(m.find("stopped at t = 1e-05 s (step 1)"), std::string::npos) << m;
  // the low face too
  EXPECT_NE(run(-0.20, 0.125).find("face x = -0.4 m"), std::string::npos);
}

TEST(BodyPeriodicFace, InsideTheFacesOrClearOfTheGrainsItRunsOn) {
  // 0.15 + 0.2345 + 0.01 = 0.3945 < 0.4
  EXPECT_EQ(run(0.15, 0.125), "");
  // across the face, but 1 m above the grains: clear of them (no grain can reach it)
  EXPECT_EQ(run(0.20, 1.0), "");
}

// [periodic] follow = "mascot": the box's centre moves to the lander, 0.2 m off centre at the
// first step (more than an eighth of the 0.8 m length), so it no longer reaches across a face.
TEST(BodyPeriodicFace, ABoxThatFollowsTheBodyKeepsItAwayFromTheFaces) {
  double centre = 0;
  EXPECT_EQ(run(0.20, 0.125, "follow = \"mascot\"", &centre), "");
  EXPECT_NEAR(centre, 0.20, 1e-12);
  // within an eighth of the length of the centre, the box stays put
  EXPECT_EQ(run(0.05, 0.125, "follow = \"mascot\"", &centre), "");
  EXPECT_DOUBLE_EQ(centre, 0.0);
  // the message of the InputError the [periodic] lines raise (empty if none)
  const auto refused = [](const std::string& periodic) -> std::string {
    try {
      run(0.0, 0.125, periodic);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  // the body must be a dynamic body of the scenario
  const std::string unknown = refused("follow = \"lander\"");
  EXPECT_NE(unknown.find("periodic.follow"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("no dynamic [[bodies]] entry has this name"), std::string::npos)
      << unknown;
  // fresh_bed renews the bed under the body the box follows: without follow it is refused
  const std::string alone = refused("fresh_bed = true");
  EXPECT_NE(alone.find("periodic.fresh_bed"), std::string::npos) << alone;
  EXPECT_NE(alone.find("needs follow = \"BODY\""), std::string::npos) << alone;
  // with it, the bed is kept and the run goes on
  EXPECT_EQ(run(0.0, 0.125, "follow = \"mascot\"\nfresh_bed = true", &centre), "");
}

}  // namespace
}  // namespace regolith
