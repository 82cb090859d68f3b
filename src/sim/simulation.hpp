// The simulation: grains, walls and their contacts advanced by one leapfrog step at a time.
// `Simulation::step` reads top to bottom as the data flow of a step (docs: README, Architecture).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../core/profile.hpp"
#include "../granular/contact_law.hpp"
#include "../granular/material.hpp"
#include "../granular/neighbour_list.hpp"
#include "../granular/particles.hpp"
#include "../rigid/rigid_bodies.hpp"
#include "../sensors/imu.hpp"
#include "../walls/wall.hpp"
#include "../walls/wall_contacts.hpp"
#include "../walls/wall_groups.hpp"
#include "checkpoint_state.hpp"
#include "floor_contact.hpp"
#include "force_passes.hpp"
#include "thread_governor.hpp"

namespace regolith {

// [periodic] follow: the box moves once the followed body is this fraction of a periodic length
// off its centre (Simulation::follow_body).
inline constexpr double kFollowSlack = 0.125;
// The ballistic skip looks for grains in flight (Simulation::ballistic_clear) at every this
// many steps, while it waits to begin.
inline constexpr std::int64_t kFlierStride = 16;

struct SimulationSettings {
  double dt = 1e-5;             // s
  Vec3 gravity = Vec3::Zero();  // m/s^2
  double skin = 0;              // m, Verlet skin
  int threads = 1;
  ContactModelChoice models;
  double max_overlap_ratio = 0.1;   // overlap / radius that counts as a blow-up
  bool rebuild_every_step = false;  // rebuild every list every step (to check the skin criterion)
  // Re-sort the grains into the neighbour list's memory order every this many steps (0: never;
  // scenarios default to 1000, simulation.resort_every). Off here, so that a test building a
  // Simulation by hand may keep indexing its grains by slot.
  std::int64_t resort_every = 0;
  // Periodic axes and their bounds (granular/pair_geometry.hpp); open space by default.
  PeriodicBox box;
  // Run each step on as many of `threads` as the machine makes fastest (sim/thread_governor.hpp;
  // scenarios default to true, simulation.adapt_threads). Off here, for fixed counts in tests and
  // the benchmark.
  bool adapt_threads = false;
  // The ballistic skip (simulation.ballistic_skip; Simulation::ballistic_clear): a step in which
  // every grain is slower than ballistic_grain_speed (m/s) and every dynamic body is clear of
  // the grains moves the bodies alone, the grains waiting at rest.
  bool ballistic_skip = false;
  double ballistic_grain_speed = 1e-3;
  // [periodic] follow: the dynamic body (index) whose centre of mass the periodic box's centre
  // follows along the periodic axes (Simulation::follow_body), or -1 for a box that stays put.
  int follow = -1;
  // [periodic] fresh_bed: once the followed body is a box length from where it last touched the
  // grains and clear of the bed as it was at the start, the grains are that start's again
  // (Simulation::refresh_bed), moved with the box: fresh ground under a lander hopping along
  // an open surface.
  bool fresh_bed = false;
};

// Per-step quantities computed in the force pass at no extra cost.
struct StepDiagnostics {
  std::int64_t contacts = 0;                // grain-grain contacts with overlap
  std::int64_t wall_contacts = 0;           // grain-wall contacts with overlap
  double max_overlap_ratio = 0;             // max over contacts of overlap / smaller radius
  std::vector<Vec3> wall_force;             // N, total force of grains on each wall
  std::vector<Vec3> wall_torque;            // N m, about each wall's current origin
  std::vector<Vec3> body_force;             // N, grains' contact force on each rigid body
  std::vector<Vec3> body_torque;            // N m, grains' contact torque about its centre of mass
  std::vector<std::int64_t> body_contacts;  // grain contacts with overlap on each rigid body
  std::vector<Vec3> body_floor_force;       // N, of the planes that stop bodies (in body_force)
};

class Simulation {
 public:
  Simulation(Particles grains, std::vector<Wall> walls, std::vector<Material> materials,
             const ContactSettings& contact, const std::vector<MaterialPairOverride>& overrides,
             const SimulationSettings& settings);

  // Makes walls with Wall::body >= 0 move with these rigid bodies (before initialize/restore).
  void attach_bodies(std::unique_ptr<RigidBodies> bodies);

  // Fixes synthetic IMUs to the attached bodies (after initialize or restore): they start from
  // the bodies' motion now. Defined in sim/sensors.cpp.
  void attach_sensors(std::vector<ImuSpec> specs);
  const std::vector<Imu>& sensors() const { return sensors_; }
  // The samples each sensor closed since the caller last cleared them, (sensors) lists.
  std::vector<std::vector<ImuSample>>& sensor_samples() { return sensor_samples_; }

  // Places walls at `time`, builds the lists and computes the first forces.
  void initialize();
  // Restores lists, history, forces and time from a checkpoint instead (bit-identical restart).
  void restore(const CheckpointState& state);
  CheckpointState checkpoint(const std::string& scenario_toml) const;

  // One leapfrog kick-drift-kick step. Throws InstabilityError on NaN or runaway overlap.
  void step();

  // Puts the grains back in the neighbour list's memory order (NeighbourList::spatial_order of
  // the positions at its last rebuild, so each slab's rows are one stretch of memory): every
  // grain array is permuted, and the neighbour list, the wall, mesh and group candidate lists
  // and the contact records follow with their history. The set of pairs and the rebuild
  // schedule stay; only the order of the force sums changes. step() calls it at every
  // settings().resort_every-th step; returns false if the grains were in order already.
  bool resort();
  std::int64_t resorts() const { return resorts_; }
  // The slot that holds grain `id` now (std::out_of_range if none does): a binary search of the
  // slots in ascending id order, which every re-sort renames.
  std::size_t slot_of(std::int64_t id) const;

  double kinetic_energy() const;  // J, translational + rotational, grains and bodies
  // Steps the ballistic skip made (bodies alone), since the start or the restart.
  std::int64_t skipped_steps() const { return skipped_steps_; }
  // The grains in flight that skipped steps move (ballistic_clear), while the skip lasts.
  std::size_t flier_count() const { return fliers_.size(); }
  // [periodic] fresh_bed: keeps the grains, their lists and the static walls' lists as they
  // are now (after initialize or restore at the start of a run, before a restart's restore) for
  // refresh_bed; throws std::logic_error unless the settings follow a body and every static wall
  // is a fixed plane whose normal lies across the periodic axes (translating the bed along them
  // must not change what it rests on; the scenario reader refuses other walls, naming them).
  void keep_fresh_bed();
  // The number of times the grains were renewed (refresh_bed), since the start.
  std::int64_t bed_refreshes() const { return bed_refreshes_; }
  // m/s, the largest grain speed at the last step that moved the grains (the skip's test; kept
  // in the checkpoint so that a restart skips where the straight run does)
  double last_grain_speed() const { return last_grain_speed_; }
  // Bytes held by each part of the state (capacity, not size), for the benchmark's breakdown.
  std::vector<std::pair<std::string, std::size_t>> memory_breakdown() const;
  const RigidBodies* bodies() const { return bodies_.get(); }
  RigidBodies* bodies() { return bodies_.get(); }
  // Force on each body at the last pass (N): contact + gravity + thrusters + joints; and its
  // torque (N m).
  const std::vector<Vec3>& body_force() const { return body_force_; }
  const std::vector<Vec3>& body_torque() const { return body_torque_; }
  // Records every contact of a body's wall in the force passes from now on (off by default):
  // contact_records() then holds those of the last pass, in wall order, then grain order.
  void set_contact_recording(bool on) { record_contacts_ = on; }
  const std::vector<ContactRecord>& contact_records() const { return contact_records_; }
  // Each dynamic body's contact with each plane that stops bodies (sim/floor_contact.hpp), body
  // by body, planes in wall order: its law and its state at the last pass.
  const std::vector<FloorContact>& floor_contacts() const { return floors_; }
  double time() const { return time_; }
  std::int64_t step_index() const { return step_index_; }
  const SimulationSettings& settings() const { return settings_; }
  // From the next step on (the bed's unloading ramps it); the forces of the last pass keep the
  // gravity they had.
  void set_gravity(const Vec3& g) { settings_.gravity = g; }
  const StepDiagnostics& diagnostics() const { return diag_; }
  Profile& profile() { return profile_; }
  // The threads each step ran on (sim/thread_governor.hpp), and another schedule for it (its
  // max_threads is the settings' threads).
  const ThreadGovernor& governor() const { return governor_; }
  void set_thread_governor(ThreadGovernor::Config c) {
    c.max_threads = settings_.threads;
    governor_ = ThreadGovernor(c);
  }
  const std::vector<PairParams>& pair_table() const { return pair_table_; }
  // The contact history the neighbour list keeps: the quantities of the sub-models in use.
  const HistoryLayout& history_layout() const { return neighbours_.history.layout(); }
  std::size_t material_count() const { return materials_.size(); }
  const std::vector<Material>& materials() const { return materials_; }
  const NeighbourList& neighbours() const { return neighbours_; }

  Particles grains;
  std::vector<Wall> walls;

 private:
  // The stages of a step (Simulation::step), each timed into the profile under its name.
  template <class F>
  auto stage(Stage s, F&& f) {
    ScopedStage timed(profile_, s);
    return f();
  }
  struct Motion {
    double max_displacement;  // m, largest grain displacement since the neighbour list's rebuild
    double max_speed;         // m/s, largest grain speed at the half step
  };
  Motion kick_drift(double dt);
  void kick(double half_dt);
  void move_walls();
  void update_lists(double max_displacement);
  // "; the deepest: ..." naming the grains (ids, positions, speeds) or the grain and wall of the
  // largest overlap ratio in the lists, for the instability message (a scan of every list,
  // once, when a run stops); empty if none is found.
  std::string deepest_overlap() const;
  // Stops the run (InstabilityError) when a body's walls reach across a face of the periodic
  // box while grains may touch them: walls are not imaged, so a grain coming back through the
  // opposite face could land inside the body.
  void check_bodies_in_box();
  // [periodic] follow: when the followed body's centre of mass is more than kFollowSlack of a
  // periodic length off the box's centre along that axis, moves the box's bounds (its lengths
  // kept) to centre it there; returns whether the box moved (the lists must then be rebuilt).
  bool follow_body();
  // [periodic] fresh_bed: whether the followed body is a box length (the longest periodic one,
  // along the periodic axes) from where it last touched the ground, touches no grain now, and
  // is clear of the kept bed; then refresh_bed puts the kept grains, moved with the box, in
  // place of the present ones, rebuilds the walls' lists and computes their forces afresh.
  bool bed_refresh_due();
  void refresh_bed();
  void note_ground_touch();  // after a full step: where the followed body touches the ground
  // Whether body b's bounding sphere is farther from the grains' bounding box (grain_box_,
  // computed here when not valid) than the skin and a grain diameter: no grain can touch it.
  bool body_clear_of_grains(std::size_t b);
  // The same against `extent` (m, a box holding grains with their radii), along the open axes.
  bool body_clear_of(const Eigen::AlignedBox3d& extent, std::size_t b) const;
  void pair_contacts();
  void wall_contacts(bool meshes);
  void sum_body_forces();
  void attach_floors();
  bool ballistic_clear();  // whether this step may move the bodies alone
  // At a skip's start: the grains faster than the skip's speed bound (fliers_, flier_mask_);
  // false if they are too many for the skip to pay (an eighth of the grains, or 64).
  bool find_fliers();
  // Whether no flier is a candidate of a static wall's list; then collects their pairs.
  bool fliers_fly_free_of_walls();
  // Every flier still free (its pairs apart, clear of the bodies), none near the lists' triggers.
  bool fliers_free() const;
  void mark_fliers();   // flier_mask_ and flier_pairs_ from fliers_ and the neighbour list
  void clear_fliers();  // no fliers (a full step, or no skip); the grains' extent recomputed
  void ballistic_step();
  void compute_forces();
  void group_pass(std::size_t group, const PassContext& ctx);
  double body_wall_displacement() const;  // m, bound on how far a body's wall moved since rebuild
  void mark_body_poses();
  bool restore_lists_and_bodies(const CheckpointState& state);
  void rebuild_wall_and_group_lists();
  void index_ids();  // id_order_ from the grains' ids
  void sense();      // the sensors stage (sim/sensors.cpp)
  void restore_sensors(const CheckpointState& state);

  std::vector<Imu> sensors_;
  std::vector<std::vector<ImuSample>> sensor_samples_;  // (sensors) samples not yet taken

  SimulationSettings settings_;
  std::vector<Material> materials_;
  std::vector<PairParams> pair_table_;
  NeighbourList neighbours_;
  std::vector<WallContactList> wall_lists_;
  std::vector<MeshContactList> mesh_lists_;
  std::vector<WallGroup> groups_;   // walls acting as one surface (walls/wall_groups.hpp)
  std::vector<int> group_of_wall_;  // (walls) index into groups_, or -1
  std::vector<GroupContactList> group_lists_;  // (groups); their members' wall lists stay empty
  std::unique_ptr<RigidBodies> bodies_;
  std::vector<FloorContact> floors_;
  std::vector<Vec3> body_force_, body_torque_;
  std::vector<Vec3> body_com_ref_;  // body poses at the last list rebuild
  std::vector<Mat3> body_rot_ref_;
  std::vector<double> body_reach_;  // m, from the centre of mass to the farthest wall point
  bool record_contacts_ = false;
  std::vector<ContactRecord> contact_records_;
  std::vector<std::vector<ContactRecord>> thread_records_;  // per thread, during a pass
  double time_ = 0;
  double last_rebuild_time_ = 0;
  std::int64_t step_index_ = 0;
  std::int64_t resorts_ = 0;
  std::int64_t skipped_steps_ = 0;
  // The ballistic skip's state: whether the last step was skipped, and the grains it moves with
  // the bodies (slots; empty but while skipping), their pairs (i, j) in the neighbour list, and
  // which slots they are (flier_mask_, sized with fliers_).
  // [periodic] fresh_bed: the grains, lists and static walls' lists kept at the start, the
  // box's lower bounds then, the kept grains' extent; where the followed body last touched the
  // ground (centre of mass), and the renewals so far
  struct FreshBed {
    Particles grains;
    PairList pairs;
    std::vector<WallContactList> walls;
    std::vector<MeshContactList> meshes;
    std::vector<GroupContactList> groups;
    Vec3 box_lo = Vec3::Zero();
    Eigen::AlignedBox3d extent;
  };
  std::unique_ptr<FreshBed> fresh_;
  Vec3 last_touch_ = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  std::int64_t bed_refreshes_ = 0;
  bool skipping_ = false;
  std::vector<std::uint32_t> fliers_;
  std::vector<std::array<std::uint32_t, 2>> flier_pairs_;
  std::vector<char> flier_mask_;
  double last_grain_speed_ = std::numeric_limits<double>::infinity();
  Eigen::AlignedBox3d grain_box_;  // the grains' extent (radii included), while they wait
  bool grain_box_valid_ = false;
  double grain_r_max_ = 0;               // m, the largest grain radius (radii are constant)
  std::vector<std::uint32_t> id_order_;  // (n) slots by ascending id
  StepDiagnostics diag_;
  Profile profile_;
  std::vector<Vec3> wall_scratch_;
  std::vector<std::int64_t> wall_contact_count_;  // (walls) of the analytic pass, per wall
  std::vector<std::uint32_t> standalone_walls_;   // the analytic walls of no group, during a pass
  double bond_reach_ = 0;  // m, bound on how far beyond touching a cohesive bond holds
  PassContext ctx_{};      // the passes' shared inputs
  // the threads' shares of the passes' loops (ctx_.work) and of the integration loops
  std::array<WorkRanges, kPassWork> work_;
  WorkRanges grain_work_;
  ThreadGovernor governor_;  // the threads of each step (ctx_.threads)
  PairPass pair_pass_ = nullptr;
  WallPass wall_pass_ = nullptr;
  MeshPass mesh_pass_ = nullptr;
  GroupPass group_pass_ = nullptr;
  bool box_moved_ = false;  // follow_body moved the box: the next lists stage rebuilds all lists
  double wall_list_drift_ = 0;  // m, grain displacement the wall lists have seen beyond d  // the
                                // wall passes' per-chunk force and torque sums
};

}  // namespace regolith
