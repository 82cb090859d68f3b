// From a scenario to a ready simulation: grains (checkpoint, settled bed, file, explicit list),
// derived k_n and dt, the initial-overlap check.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "../model/scenario.hpp"
#include "simulation.hpp"
#include "timestep.hpp"

namespace regolith {

// Called now and then while a bed settles, unloads and relaxes (build_setup): the phase, the
// simulated time of that phase (s, from 0 at its start; the unloading's is how far its ramp and
// hold have gone, which leaves out the ramp's waits) and its bound (s: the settling and the
// relaxation end there at the latest; the unloading's nominal ramp and hold), the step, the
// kinetic energy per grain (J) and the threshold it must fall below (J; the unloading shows the
// relaxation's).
enum class SettlePhase { kSettling, kUnloading, kRelaxing };
using SettleProgress = std::function<void(SettlePhase phase, double time, double bound,
                                          long long step, double ke_per_grain, double threshold)>;

// How a freshly settled bed came back to rest on the run's spring (build_setup, after settling).
struct BedRelaxation {
  std::int64_t steps = 0;       // steps on the run's k_n and dt
  double time = 0;              // s, simulated
  double ke_per_grain = 0;      // J, at the end
  double ke_target = 0;         // J, grains.bed.settle.ke_per_grain or its default
  double wall_force = 0;        // N, the still walls' force along gravity at the end
  double wall_force_start = 0;  // N, the same at its start (after the unloading, if any)
  double weight = 0;            // N, sum of m g over the grains settled
  bool at_rest = false;         // both within their targets
};

struct Setup {
  DerivedTimestep timestep;
  std::unique_ptr<Simulation> sim;
  std::vector<std::int64_t> named_grain;  // id of each [[grains.list]] entry, in order
  // bed grains (checkpoint, settled bed, grains.file) have the ids [0, bed_grains); slots are
  // in memory order (Simulation::slot_of finds a grain)
  std::size_t bed_grains = 0;
  std::size_t file_grains = 0;  // of them from grains.file
  bool bed_from_cache = false;
  BedRelaxation relaxation;  // of a bed settled now (all zero for one loaded from its cache)
  double unload_time = 0;    // s of its unloading on the settling spring (0: none)
};

// Grains with radii and masses only (for validate and for deriving dt before placing a bed).
Particles grain_masses(const Scenario& s);

// The inputs of the k_n/dt derivation, taken from the scenario's [timestep], [contact] and bed
// (derive_timestep(timestep_inputs(s), grain_masses(s))).
TimestepInputs timestep_inputs(const Scenario& s);

// A speed a scenario starts something at: a listed grain, the fastest grain of grains.file, a
// dynamic body.
struct InitialSpeed {
  std::string key;   // "grains.list.0.velocity", "grains.file", "bodies.1.velocity"
  std::string what;  // "grain 'impactor'", "the fastest grain of bed.csv (line 12)", "body 'cube'"
  double speed = 0;  // m/s
};
std::vector<InitialSpeed> initial_speeds(const Scenario& s);

// One warning line for each initial speed above the speed k_n was chosen for
// (DerivedTimestep::design_speed): its impacts would overlap more than timestep.overlap_max.
std::string speed_warnings(const std::vector<InitialSpeed>& speeds, const DerivedTimestep& d,
                           const TimestepInputs& in);

// A sensor samples at most once a step: rate <= 1/dt, else InputError naming sensors.K.rate.
void check_sensor_rates(const Scenario& s, double dt);

// Builds everything; settles and caches the bed when the scenario asks for one. The grains of
// grains.file move into the simulation: s.file_grains is empty afterwards (Setup::file_grains
// keeps their count), so that a bed of 10^6 grains is not held twice.
Setup build_setup(Scenario& s, int threads, const SettleProgress& progress);

// m: the bed surface under x, the mean top (z + r) of the 10 highest bed grains (ids below
// bed_grains, other than `exclude` (an intruder settled with the bed)) within a horizontal
// distance `column` of x, across periodic faces; NaN if no bed grain lies there. `highest`, if
// given, receives the highest of those tops (a boulder's, where one stands in the column).
double bed_surface_under(const Particles& grains, std::size_t bed_grains, const Vec3& x,
                         double column, const PeriodicBox& box, std::int64_t exclude = -1,
                         double* highest = nullptr);

// Grain-grain and grain-wall overlaps above max_initial_overlap * radius are refused, with an
// InputError naming `file`: grains in slots >= first_checked against every grain and wall,
// every grain against the walls of bodies. Pairs meet across the faces of a periodic `box`.
void check_initial_overlaps(const std::string& file, double max_initial_overlap, const Particles& p,
                            const std::vector<Wall>& walls, std::size_t first_checked,
                            const PeriodicBox& box = {});

// Refuses (InputError naming periodic.x, .y or .z) a periodic length below twice the
// interaction range 2 r_max + skin, across which a grain would meet two images of another.
void check_periodic_box(const Scenario& s, const std::vector<double>& radius, double skin);

}  // namespace regolith
