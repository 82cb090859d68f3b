// A scenario: everything a run needs, as plain data with defaults that mirror the TOML tables
// (docs/scenarios.md lists every key with its unit and default). Nothing here parses: the
// reader (src/io/scenario_reader.hpp) fills and validates these structs once, and the set-up
// (src/sim/setup.hpp) turns them into a simulation and the small input structs the physics
// functions take (TimestepInputs, ...).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "../core/types.hpp"
#include "../granular/bed.hpp"
#include "../granular/material.hpp"
#include "../granular/pair_geometry.hpp"
#include "../rigid/rigid_bodies.hpp"
#include "../sensors/imu.hpp"
#include "../walls/wall.hpp"

namespace regolith {

// A grain given explicitly ([[grains.list]]), e.g. an impactor.
struct GrainSpec {
  std::string name;  // optional label a probe can refer to
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero(), spin = Vec3::Zero();
  double radius = 0;
  std::uint16_t material = 0;
  double density = 0;  // kg/m^3; 0 = the material's
  bool fixed = false;  // glued in place: at rest, infinite mass (Particles::fix)
  // placed before the bed and settled with it (an intruder at the bottom): one of the bed's
  // grains from then on, in its saved cache too
  bool with_bed = false;
};

struct BedSpec {
  bool enabled = false;
  std::size_t count = 0;
  std::uint16_t material = 0;
  SizeDistribution size;
  BedRegion region;
  double gap = 0.05;                   // lattice spacing = largest diameter * (1 + gap)
  double settle_time_max = 2.0;        // s
  double relax_time_max = 0;           // s of relaxation on the run's spring; 0 = settle_time_max
  double settle_ke_per_grain = 0;      // J; 0 = 1e-4 m g r of a mean grain (speeds ~ 1 cm/s)
  std::optional<Vec3> settle_gravity;  // m/s^2, default: the scenario's gravity
  // Settling may use another spring (k_n * factor) with the step scaled by 1/sqrt(factor), so
  // the same steps resolve a contact: softer to settle fast, stiffer for grains that fall far.
  double settle_stiffness_factor = 1.0;
  // s of unloading on the settling spring, from the settling gravity to the gravity at which its
  // overlaps are the run's (g_run x factor), before the relaxation; 0 = automatic
  double unload_time = 0;
  std::string save;  // path of the settled-bed checkpoint, reused if it matches
  std::uint64_t seed = 1;

  // s, the bound on the relaxation on the run's spring
  double relax_time_bound() const { return relax_time_max > 0 ? relax_time_max : settle_time_max; }
};

struct TimestepSpec {
  double dt = 0;                      // s; 0 = derived
  double steps_per_contact = 30;      // Eq. 2.1 and Sec. 2.3.3: a contact resolved by >= 30 steps
  double min_steps_per_contact = 10;  // below this a run is refused
  double v_max = 0;                   // m/s, expected largest impact speed (Eq. 1.13)
  double overlap_max = 0.01;          // allowed overlap / smallest radius (Sec. 1.3: 1%)
  double bed_height = 0;              // m, for Eq. 1.14; 0 = from the bed
  double packing_fraction = 0.6;      // phi of Eq. 1.14
  double skin = 0;                    // m; 0 = 0.2 * median grain radius
};

struct OutputSpec {
  double snapshot_interval = 0;           // s; 0 = 50 snapshots over the run
  double timeseries_interval = 0;         // s; 0 = 1000 rows over the run
  double checkpoint_interval = 0;         // s of simulated time; 0 = 10 checkpoints over the run
  double checkpoint_wall_interval = 300;  // s of wall-clock time between checkpoints; 0 = off
  double progress_interval = 2.0;         // s of wall time between progress lines on a terminal
  bool body_contacts = false;             // every grain-body contact at each snapshot, in /contacts
};

struct ProbeSpec {
  std::string type;          // "penetration", "touchdown" or "bounce"
  std::string grain;         // penetration: name of a [[grains.list]] entry, or
  std::string body;          // name of a dynamic [[bodies]] entry
  double column_radius = 0;  // m, bed surface measured within this distance of the grain's axis
  // touchdown (sim/touchdown.hpp): a sampler head on a hysteretic-spring arm under a spacecraft
  std::string name;         // labels /summary/NAME
  std::string head;         // dynamic [[bodies]] entry pushed into the bed
  std::string spacecraft;   // dynamic [[bodies]] entry carrying it
  std::string joint;        // prismatic [[joints]] entry with a hysteretic spring between them
  double speed_time = 2.0;  // s, when the spacecraft's vertical speed is sampled
  // surface_z given: the bed surface (m), not measured (a run without a bed needs it)
  bool surface_given = false;
  double surface_z = 0;
  // bounce (sim/bounce.hpp): body, name, and how long the contact force stays zero before a
  // contact phase ends
  double quiet_time = 0.1;     // s
  Vec3 normal = Vec3::Zero();  // the ground's outward normal (unit), zero: against gravity
};

struct Scenario {
  std::filesystem::path path;
  std::string name;
  std::string resolved_toml;  // after --set overrides
  // Everything a settled bed depends on, as resolved TOML: [materials], [contact], [timestep],
  // [[walls]], [grains.bed] and the gravity. A cached bed is reused only when this matches.
  std::string bed_inputs;
  double duration = 0;          // s
  Vec3 gravity = Vec3::Zero();  // m/s^2
  int threads = 1;
  double max_overlap_ratio = 0.1;     // a run stops when an overlap exceeds this / radius
  double max_initial_overlap = 0.01;  // initial overlaps above this / radius are refused
  bool body_collisions = false;       // Bullet's collisions between bodies (meshes and shells)
  // steps between re-sorts of the grains into memory order (0 = never; as LAMMPS' atom_modify
  // sort, whose default is 1000 steps too)
  std::int64_t resort_every = 1000;
  // each step on as many of `threads` as make it fastest on this machine now
  // (sim/thread_governor.hpp): a busy machine slows a run on more threads than it has free cores
  bool adapt_threads = true;
  // steps with the grains at rest and every body clear of them move the bodies alone
  // (Simulation::ballistic_clear): grains count as at rest below this speed (m/s)
  bool ballistic_skip = false;
  double ballistic_grain_speed = 1e-3;
  PeriodicBox box;         // [periodic]: the axes along which grains wrap, and their bounds
  int follow = -1;         // [periodic] follow: the dynamic body (index) the box's centre follows
  bool fresh_bed = false;  // [periodic] fresh_bed: the bed renewed under a body that hopped on

  std::vector<Material> materials;
  std::map<std::string, std::uint16_t> material_index;
  ContactSettings contact;  // k_n = 0 when derived
  std::vector<MaterialPairOverride> pair_overrides;
  std::vector<Wall> walls;              // Wall::body indexes `bodies`
  std::vector<std::string> body_names;  // every [[bodies]] entry (kinematic ones too), in order
  std::vector<BodySpec> bodies;         // the dynamic bodies, integrated by Bullet
  // (bodies) m: [[bodies]] clearance, the height of the body's lowest point above the bed
  // surface under it once the bed has settled (NaN: placed as given)
  std::vector<double> body_clearance;
  // The tables of each body preset file ([[bodies]] preset, assets/bodies/) as TOML, in the order
  // read, for the restart fingerprint: the presets' walls are in no table of the scenario.
  std::string body_presets;
  std::vector<JointSpec> joints;
  std::vector<ThrusterSpec> thrusters;  // [[thrusters]], ThrusterSpec::body indexes `bodies`

  // Grain sources, in slot order: checkpoint, bed, file, list.
  std::string grains_checkpoint;  // start from a checkpoint's grains
  BedSpec bed;
  std::string grains_file;             // grains.file as written (a .csv or LAMMPS .data file)
  std::vector<GrainSpec> file_grains;  // its grains, materials resolved, in the file's order
  std::vector<GrainSpec> grains;       // [[grains.list]]
  std::optional<double> fixed_below;   // m: grains whose centre starts below this z are fixed

  TimestepSpec timestep;
  OutputSpec output;
  std::vector<ProbeSpec> probes;
  std::vector<ImuSpec> sensors;  // [[sensors]], ImuSpec::body indexes `bodies`
};

}  // namespace regolith
