// The small bed two tests settle: 300 glass beads of 1 mm in a cylinder of 8 mm radius, settled
// on k_n x 0.04 (the main job's factor), the run's k_n from v_max = 1 m/s
// (tests/unit/test_bed_relaxation.cpp, tests/unit/test_settling_resume.cpp).
#pragma once

namespace regolith::testing {

inline constexpr const char* kSmallGlassBed = R"(
[simulation]
duration = 0.01
gravity = [0.0, 0.0, -9.81]
threads = 1
[materials.glass]
preset = "glass_beads"
[contact]
k_n = "auto"
[timestep]
dt = "auto"
v_max = 1.0
[[walls]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "glass"
[[walls]]
name = "side"
type = "cylinder"
base_center = [0.0, 0.0, 0.0]
axis = [0.0, 0.0, 1.0]
radius = 0.008
height = 0.06
side = "inner"
material = "glass"
[grains.bed]
count = 300
material = "glass"
seed = 3
size = { type = "mono", radius = 1e-3 }
region = { type = "cylinder", base_center = [0.0, 0.0, 0.0], radius = 0.008, height = 0.06 }
settle = { time_max = 0.5, stiffness_factor = 0.04 }
)";

}  // namespace regolith::testing
