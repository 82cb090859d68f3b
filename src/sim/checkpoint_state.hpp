// The state of a run as one plain record: everything the next step reads, so that a restart
// from a checkpoint continues bit for bit (same thread count). Each part serializes itself,
// named and typed (core/state_archive.hpp); the record only places the parts in groups, the
// layout of docs/output.md ("Checkpoints"). io/checkpoint.hpp writes it to HDF5.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "../core/state_archive.hpp"
#include "../granular/neighbour_list.hpp"
#include "../granular/particles.hpp"
#include "../rigid/rigid_bodies.hpp"
#include "../sensors/imu.hpp"
#include "../walls/mesh_contact.hpp"
#include "../walls/wall_contacts.hpp"
#include "../walls/wall_groups.hpp"
#include "bounce.hpp"
#include "scenario_fingerprint.hpp"
#include "touchdown_record.hpp"

namespace regolith {

// A rigid body: Bullet's state, and the granular step's own record of it.
struct BodyRecord {
  BodyState motion;
  Vec3 force = Vec3::Zero();           // N, of the last pass: contact + gravity + thrust + joints
  Vec3 torque = Vec3::Zero();          // N m, about the centre of mass
  Vec3 contact_force = Vec3::Zero();   // N, the grains' part of it
  Vec3 contact_torque = Vec3::Zero();  // N m
  // the pose at the last rebuild of the body's walls' lists, from which their trigger follows
  Vec3 com_at_rebuild = Vec3::Zero();           // m
  Mat3 rotation_at_rebuild = Mat3::Identity();  // since t = 0
  // the contact history against each plane that stops bodies, in wall order (sim/floor_contact.hpp)
  std::vector<ContactHistory> floor_history;

  void serialize(StateArchive& ar);
};

struct CheckpointState {
  double time = 0;  // s
  std::int64_t step = 0;
  std::string scenario_toml;  // the resolved scenario the state belongs to
  int threads = 1;            // thread count the run used (bit identity needs the same)
  // m/s, the largest grain speed at the last step that moved the grains (the ballistic skip's
  // test: Simulation::ballistic_clear); absent in older checkpoints (then infinity: no skip
  // before the first step)
  double last_grain_speed = std::numeric_limits<double>::infinity();
  // /fingerprint: the scenario the run was started under (a restart under another is refused);
  // no parts in a settled bed's checkpoint and in checkpoints written before it was recorded
  ScenarioFingerprint fingerprint;
  // a ballistic skip under way at the checkpoint (Simulation::ballistic_clear), and the slots of
  // the grains in flight it moves (absent when none, and in older checkpoints)
  bool skipping = false;
  std::vector<std::uint32_t> skip_fliers;
  // [periodic] fresh_bed: where the followed body last touched the ground (m, its centre of
  // mass) and the renewals of the bed so far (absent without it)
  bool has_fresh_bed = false;
  Vec3 fresh_bed_touch = Vec3::Zero();
  std::int64_t bed_refreshes = 0;
  // m, the periodic box's bounds at the checkpoint (written for periodic runs; a box that follows
  // a body, [periodic] follow, has moved from the scenario's); absent in older checkpoints
  bool has_box = false;
  Vec3 box_lo = Vec3::Zero(), box_hi = Vec3::Zero();

  Particles particles;  // /grains: every field, with force and torque of the last force pass

  // /lists: the contact lists and their history
  double skin = 0;               // m, Verlet skin the lists were built with
  double last_rebuild_time = 0;  // s, of the wall lists
  double wall_list_drift = 0;    // m, grain displacement the wall lists have seen beyond it
  PairList pairs;                // /lists/pairs: the neighbour list verbatim
  // /lists/walls/NAME: each wall's candidate list, in wall order (a mesh wall's, and those of a
  // group's members, are empty: their contacts are in meshes and groups)
  std::vector<Named<WallContactList>> walls;
  std::vector<Named<MeshContactList>> meshes;   // /lists/meshes/NAME: mesh walls, in wall order
  std::vector<Named<GroupContactList>> groups;  // /lists/groups/NAME, NAME the first wall's

  std::vector<Named<BodyRecord>> bodies;  // /bodies/NAME
  std::vector<Named<JointState>> joints;  // /joints/NAME
  std::vector<Named<ImuState>> sensors;   // /sensors/NAME (absent in older checkpoints)
  // /probes/NAME: what each touchdown probe has seen so far (absent in older checkpoints)
  std::vector<Named<TouchdownRecord>> probes;
  // /bounce_probes/NAME: what each bounce probe has seen (absent in older checkpoints)
  std::vector<Named<BounceRecord>> bounce_probes;

  void serialize(StateArchive& ar);
};

// Writes atomically (PATH.tmp -> fsync -> rename). Throws std::runtime_error on I/O failure.
void write_checkpoint(const std::filesystem::path& path, const CheckpointState& state);
// Reads a checkpoint; a missing, truncated, foreign or older file raises InputError naming it.
CheckpointState read_checkpoint(const std::filesystem::path& path);

}  // namespace regolith
