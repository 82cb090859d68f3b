#include "sim/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "granular/contact_models/registry.hpp"
#include "sim/force_passes.hpp"

namespace regolith {

namespace {
// Grains per chunk of the integration loops (a few microseconds of work each).
constexpr std::size_t kGrainChunk = 1024;
}  // namespace

Simulation::Simulation(Particles g, std::vector<Wall> w, std::vector<Material> materials,
                       const ContactSettings& contact,
                       const std::vector<MaterialPairOverride>& overrides,
                       const SimulationSettings& settings)
    : grains(std::move(g)),
      walls(std::move(w)),
      settings_(settings),
      materials_(std::move(materials)),
      pair_table_(resolve_pair_table(materials_, contact, overrides)) {
  settings_.threads = std::clamp(settings_.threads, 1,
                                 64);  // more threads than this machine-sized bound help no pass
  settings_.models = contact.models;
  // m: how far beyond touching a cohesive bond may hold; the lists must reach it
  double max_range = 0, max_radius = 0;
  for (const PairParams& p : pair_table_)
    if (p.models.cohesion != CohesionModel::kNone)
      max_range = std::max(max_range, p.cohesion_range);
  for (double r : grains.radius) max_radius = std::max(max_radius, r);
  grain_r_max_ = max_radius;
  bond_reach_ = max_range * max_radius;
  pair_pass_ = pair_pass_for(pair_table_);
  wall_pass_ = wall_pass_for(pair_table_);
  mesh_pass_ = mesh_pass_for(pair_table_);
  group_pass_ = group_pass_for(pair_table_);
  ctx_ = PassContext{};
  ctx_.pair_table = pair_table_.data();
  ctx_.n_materials = materials_.size();
  ctx_.dt = settings_.dt;
  ctx_.threads = settings_.threads;  // until the governor picks another count
  ctx_.work = work_.data();
  ThreadGovernor::Config gc;
  gc.max_threads = settings_.threads;
  gc.adapt = settings_.adapt_threads;
  governor_ = ThreadGovernor(gc);
  ctx_.bond_reach = bond_reach_;
  if (bond_reach_ > 0 && 2 * bond_reach_ >= settings_.skin)
    throw InputError("contact", "cohesion_range", std::to_string(max_range),
                     "a bond's range (" + std::to_string(bond_reach_) +
                         " m for the largest grain) must be below half the Verlet skin (" +
                         std::to_string(settings_.skin) + " m): lower it or raise timestep.skin");
  neighbours_.configure(grains.radius, settings_.skin);
  neighbours_.set_box(settings_.box);
  ctx_.space = PairSpace(settings_.box);
  neighbours_.history = HistoryStore(regolith::history_layout(pair_table_));
  diag_.wall_force.assign(walls.size(), Vec3::Zero());
  diag_.wall_torque.assign(walls.size(), Vec3::Zero());
  groups_ = find_wall_groups(walls);
  group_of_wall_.assign(walls.size(), -1);
  for (std::size_t g = 0; g < groups_.size(); ++g)
    for (std::uint32_t w : groups_[g].walls) group_of_wall_[w] = int(g);
  index_ids();
}

void Simulation::rebuild_wall_and_group_lists() {
  rebuild_wall_lists(grains, walls, settings_.skin, wall_lists_, ctx_.threads, history_layout());
  rebuild_group_lists(groups_, wall_lists_, group_lists_);
}

void Simulation::attach_bodies(std::unique_ptr<RigidBodies> bodies) {
  bodies_ = std::move(bodies);
  const std::size_t nb = bodies_ ? bodies_->size() : 0;
  body_force_.assign(nb, Vec3::Zero());
  body_torque_.assign(nb, Vec3::Zero());
  diag_.body_force.assign(nb, Vec3::Zero());
  diag_.body_torque.assign(nb, Vec3::Zero());
  diag_.body_contacts.assign(nb, 0);
  body_com_ref_.assign(nb, Vec3::Zero());
  body_rot_ref_.assign(nb, Mat3::Identity());
  body_reach_.assign(nb, 0.0);
  for (Wall& w : walls) {
    if (w.body < 0) continue;
    if (std::size_t(w.body) >= nb) throw std::logic_error("wall of a body that does not exist");
    const BodySpec& b = bodies_->spec(w.body);
    w.inv_mass = 1.0 / b.mass;
    body_reach_[w.body] = std::max(body_reach_[w.body], (w.origin0 - b.com).norm() + w.extent());
  }
  diag_.body_floor_force.assign(nb, Vec3::Zero());
  attach_floors();
}

// A contact for each dynamic body with closed meshes and each plane that stops bodies: the
// vertices of the body's meshes, and the pair's law (the body's first mesh's material against
// the plane's) at the plane's body_k_n or at the stiffness derived for the body.
void Simulation::attach_floors() {
  floors_.clear();
  const std::size_t n_mat = materials_.size();
  for (std::size_t b = 0; bodies_ && b < bodies_->size(); ++b) {
    const BodySpec& spec = bodies_->spec(b);
    std::vector<Vec3> vertices;
    int material = -1;
    for (const Wall& w : walls) {
      if (w.body != int(b) || w.shape != WallShape::kMesh || !w.mesh->closed) continue;
      if (material < 0) material = w.material;
      for (const Vec3& x : w.mesh->mesh.vertices)
        vertices.push_back(w.origin0 + w.frame0 * x - spec.com);
    }
    if (vertices.empty()) continue;
    double size = 0;
    for (const Vec3& v : vertices) size = std::max(size, v.norm());
    for (std::size_t p = 0; p < walls.size(); ++p) {
      const Wall& plane = walls[p];
      if (!plane.body_contact) continue;
      FloorContact fc;
      fc.body = int(b);
      fc.wall = int(p);
      const PairParams& pair = pair_table_[std::size_t(material) * n_mat + plane.material];
      const double k =
          plane.body_k_n > 0 ? plane.body_k_n : floor_stiffness(spec.mass, pair, settings_.dt);
      fc.params = scaled_pair_params(pair, k);
      fc.vertices = vertices;
      fc.size = size;
      floors_.push_back(std::move(fc));
    }
  }
}

void Simulation::initialize() {
  move_walls();
  grains.wrap_into(settings_.box);
  neighbours_.rebuild(grains, ctx_.threads);
  rebuild_wall_and_group_lists();
  rebuild_mesh_lists(grains, walls, settings_.skin, mesh_lists_, ctx_.threads);
  last_rebuild_time_ = time_;
  mark_body_poses();
  compute_forces();
}

void Simulation::mark_body_poses() {
  for (std::size_t b = 0; bodies_ && b < bodies_->size(); ++b) {
    body_com_ref_[b] = bodies_->com(b);
    body_rot_ref_[b] = bodies_->rotation(b);
  }
}

double Simulation::body_wall_displacement() const {
  double d = 0;
  for (std::size_t b = 0; bodies_ && b < bodies_->size(); ++b) {
    const Mat3 turn = bodies_->rotation(b) * body_rot_ref_[b].transpose();
    const double c = std::clamp(0.5 * (turn.trace() - 1.0), -1.0, 1.0);
    const double angle = std::acos(c);
    // a point at distance <= reach from the centre of mass moves by at most
    // |d com| + 2 sin(angle/2) reach <= |d com| + angle reach
    d = std::max(d, (bodies_->com(b) - body_com_ref_[b]).norm() +
                        (angle > 0 ? angle * body_reach_[b] : 0.0));
  }
  return d;
}

// One step, as data flows (leapfrog kick-drift-kick, as pkdgrav; thesis Sec. 1.3): a list of
// named stages, each timed into the profile (core/profile.hpp).
void Simulation::step() {
  if (fresh_ && bed_refresh_due()) refresh_bed();
  if (ballistic_clear()) {
    ballistic_step();
    return;
  }
  grain_box_valid_ = false;
  clear_fliers();  // (a full step: the grains' extent holds them all again)
  const auto start = Profile::Clock::now();
  ctx_.threads = governor_.threads();
  const double dt = settings_.dt;
  const Motion motion = stage(Stage::kKickDrift, [&] { return kick_drift(dt); });
  last_grain_speed_ = motion.max_speed;
  if (bodies_) {
    stage(Stage::kBodies, [&] { bodies_->drift(dt); });
    stage(Stage::kHardStops, [&] { bodies_->apply_hard_stops(); });
  }
  time_ += dt;
  ++step_index_;
  if (bodies_ && settings_.follow >= 0 && follow_body()) box_moved_ = true;
  if (bodies_) check_bodies_in_box();  // the bodies' new poses, at the step's end time
  stage(Stage::kWalls, [&] { move_walls(); });
  stage(Stage::kLists, [&] {
    update_lists(motion.max_displacement);
    if (settings_.resort_every > 0 && step_index_ % settings_.resort_every == 0) resort();
  });
  grain_box_valid_ = false;  // (a list rebuild may have wrapped grains across periodic faces)
  ctx_.pair_gap_reach = motion.max_speed * dt;  // two grains close at most at twice the speed
  stage(Stage::kPairs, [&] { pair_contacts(); });
  stage(Stage::kWallContacts, [&] { wall_contacts(false); });
  stage(Stage::kMeshContacts, [&] { wall_contacts(true); });
  if (bodies_) stage(Stage::kBodySums, [&] { sum_body_forces(); });
  stage(Stage::kKick, [&] { kick(0.5 * dt); });
  if (!sensors_.empty()) stage(Stage::kSensors, [&] { sense(); });
  if (fresh_) note_ground_touch();
  if (!(diag_.max_overlap_ratio <= settings_.max_overlap_ratio)) {
    std::ostringstream m;
    m << "unstable at t = " << time_ << " s (step " << step_index_ << "): maximum overlap is "
      << diag_.max_overlap_ratio * 100 << "% of a grain radius (bound "
      << settings_.max_overlap_ratio * 100 << "%" << deepest_overlap()
      << "). The time step is too large for the stiffness or k_n too small for the speeds.";
    throw InstabilityError(m.str());
  }
  governor_.after_step(std::chrono::duration<double>(Profile::Clock::now() - start).count());
}

// The ballistic skip: a lander's hop between contacts on a low-gravity body lasts minutes
// (MASCOT's ~11 minutes of bounces on Ryugu), millions of steps of a bed that is at rest. While
// the grains are at rest (every one slower than ballistic_grain_speed at the last step that moved
// them) and every dynamic body is clear of them (its walls' bounding sphere farther from the
// grains' extent than the skin plus a grain diameter), a step moves the bodies alone: gravity,
// thrusters, joints and planes that stop bodies act, the grains keep their state, forces and
// lists, and the walls of prescribed motion must be fixed (else they would pass the waiting
// grains). It is safe in that no grain can touch a body over a skipped step: the clearance
// exceeds what a body moves in a step by far, and the test runs every step, so the grains move
// again (their lists rebuilt on their triggers) before a body comes within the skin.
//
// The lander's impact throws grains up, and at Ryugu's gravity a grain thrown at 1 cm/s flies for
// two minutes: a bed at rest but for its ejecta would never be skipped. So the grains faster than
// the bound may fly on through a skip if they fly free: at the skip's start each such grain
// ("flier") must have no pair in the neighbour list within reach (touching, or closing within a
// step) and be no candidate of a static wall, and there must be at most an eighth of the
// grains (or 64). A skipped step then moves each flier as a step would move a grain without
// contacts: the same leapfrog under gravity alone, bit for bit. Every step the skip re-checks,
// before it moves anything, that each flier's pairs are still apart by more than two grains close
// in a step, that each flier is clear of every body (as the bed's extent is), and that no flier
// comes within a step of the lists' rebuild triggers (half the skin from its position at the
// neighbour list's rebuild; the skin with the wall lists' drift): a pair that was not in the
// list cannot meet before a rebuild, so the pairs checked are all the pairs that could. When a
// check fails, the step is a full one (and rebuilds what it must).
//
// What it leaves out is the bed's own slow motion below the speed bound: grains creeping, or
// grains in flight slower than the bound (near the top of their arc), wait where they are until
// the body comes back or the skip ends.
bool Simulation::ballistic_clear() {
  const bool was_skipping = skipping_;
  skipping_ = false;
  if (!settings_.ballistic_skip || !bodies_ || grains.size() == 0) return false;
  for (const Wall& w : walls)
    if (w.body < 0 && w.motion.kind != MotionKind::kFixed) return false;
  const auto bodies_clear = [&] {
    for (std::size_t b = 0; b < bodies_->size(); ++b)
      if (!body_clear_of_grains(b)) return false;
    return true;
  };
  if (!was_skipping) {  // a skip would begin: which grains fly, and whether they fly free
    clear_fliers();     // (and the grains' extent, which leaves the fliers out)
    if (!(last_grain_speed_ < settings_.ballistic_grain_speed)) {
      // grains in flight, looked for at every kFlierStride-th step only: a bed in motion under
      // the body would otherwise pay the search at every step (the step index makes it the same
      // steps in a restarted run)
      const bool found = step_index_ % kFlierStride == 0 && find_fliers() && bodies_clear() &&
                         fliers_fly_free_of_walls();
      if (!found) {
        clear_fliers();
        return false;
      }
    }
  }
  if (!fliers_free() || !bodies_clear()) return false;
  skipping_ = true;
  return true;
}

void Simulation::clear_fliers() {
  fliers_.clear();
  flier_pairs_.clear();
  flier_mask_.clear();
  grain_box_valid_ = false;
}

bool Simulation::find_fliers() {
  const std::size_t n = grains.size();
  const double v2 = settings_.ballistic_grain_speed * settings_.ballistic_grain_speed;
  for (std::size_t i = 0; i < n; ++i)
    if (!grains.fixed(i) && !(grains.velocity[i].squaredNorm() < v2)) {
      fliers_.push_back(std::uint32_t(i));
      // (not a bed at rest with a few ejecta, whose pairs the skip would check every step)
      if (fliers_.size() > std::max<std::size_t>(n / 8, 64)) return false;
    }
  flier_mask_.assign(n, 0);
  for (std::uint32_t i : fliers_) flier_mask_[i] = 1;
  return true;
}

bool Simulation::fliers_fly_free_of_walls() {
  // a flier within reach of a static wall at the lists' last rebuild is not in free flight
  const auto near_static = [&](const std::vector<std::uint32_t>& candidates) {
    for (std::uint32_t g : candidates)
      if (flier_mask_[g]) return true;
    return false;
  };
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (walls[w].body >= 0) continue;
    if (near_static(wall_lists_[w].grain) || near_static(mesh_lists_[w].grain)) return false;
  }
  for (std::size_t g = 0; g < groups_.size(); ++g)
    if (walls[groups_[g].walls.front()].body < 0 && near_static(group_lists_[g].grain))
      return false;
  mark_fliers();
  return true;
}

void Simulation::mark_fliers() {
  flier_mask_.assign(grains.size(), 0);
  for (std::uint32_t i : fliers_) flier_mask_[i] = 1;
  flier_pairs_.clear();
  const NeighbourList& nl = neighbours_;
  for (std::size_t i = 0; i + 1 < nl.row_start.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k)
      if (flier_mask_[i] || flier_mask_[nl.partner[k]])
        flier_pairs_.push_back({std::uint32_t(i), nl.partner[k]});
}

bool Simulation::fliers_free() const {
  if (fliers_.empty()) return true;
  const double dt = settings_.dt, skin = settings_.skin;
  const Vec3* x = grains.position.data();
  const double* r = grains.radius.data();
  double v_max = 0;
  for (std::uint32_t i : fliers_) v_max = std::max(v_max, grains.velocity[i].norm());
  // (a flier's speed changes by |g| dt over the step: the margins below take twice the speed)
  const double step_reach = 2 * (v_max + settings_.gravity.norm() * dt) * dt;
  for (const auto& [i, j] : flier_pairs_) {
    const double reach = r[i] + r[j] + 2 * step_reach;
    if (neighbours_.space().displacement(x[i], x[j]).squaredNorm() < reach * reach) return false;
  }
  // no flier may reach the lists' triggers within the step (update_lists)
  const std::vector<Vec3>& ref = neighbours_.reference_position;
  if (ref.size() != grains.size()) return false;
  double d_max = 0;
  for (std::uint32_t i : fliers_) d_max = std::max(d_max, (x[i] - ref[i]).norm());
  d_max += step_reach;
  if (2 * d_max > skin || wall_list_drift_ + d_max > skin) return false;
  // (through the nearest image, however far: a body that flew on beside the box is over the
  // fliers' images, which the next full step, moving the box that follows it, wraps next to it)
  const PeriodicBox& box = settings_.box;
  for (std::size_t b = 0; b < bodies_->size(); ++b) {
    const Vec3 c = bodies_->com(b);
    for (std::uint32_t i : fliers_) {
      Vec3 d = x[i] - c;
      for (int a = 0; a < 3; ++a)
        if (box.periodic[a]) d[a] -= box.length(a) * std::round(d[a] / box.length(a));
      if (d.norm() - r[i] - body_reach_[b] <= skin + 2 * grain_r_max_ + step_reach) return false;
    }
  }
  return true;
}

bool Simulation::body_clear_of(const Eigen::AlignedBox3d& extent, std::size_t b) const {
  // along a periodic axis the bed has no end: only the open axes part it from the body (a body
  // beside the box is above or below one of the grains' images)
  const Vec3 c = bodies_->com(b);
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    if (settings_.box.periodic[a]) continue;
    const double out = std::max({extent.min()[a] - c[a], c[a] - extent.max()[a], 0.0});
    d2 += out * out;
  }
  return std::sqrt(d2) - body_reach_[b] > settings_.skin + 2 * grain_r_max_;
}

namespace {
// m, the box holding the grains with their radii, but for those `leave_out` marks (if not empty).
Eigen::AlignedBox3d grain_extent(const Particles& p, const std::vector<char>& leave_out) {
  Eigen::AlignedBox3d box;
  box.setEmpty();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!leave_out.empty() && leave_out[i]) continue;
    box.extend(Vec3(p.position[i] - Vec3::Constant(p.radius[i])));
    box.extend(Vec3(p.position[i] + Vec3::Constant(p.radius[i])));
  }
  return box;
}
}  // namespace

bool Simulation::body_clear_of_grains(std::size_t b) {
  if (!grain_box_valid_) {
    grain_box_ = grain_extent(grains, flier_mask_);  // (fliers_free tests them one by one)
    grain_box_valid_ = true;
  }
  return body_clear_of(grain_box_, b);
}

// One step of the bodies alone (the ballistic skip): their leapfrog with the forces of
// sum_body_forces, the grains' share of them zero; the fliers' leapfrog under gravity alone, as
// kick_drift and kick would do it (their forces are their weight, their torques zero).
void Simulation::ballistic_step() {
  const double dt = settings_.dt, h = 0.5 * dt;
  for (std::size_t b = 0; b < bodies_->size(); ++b)
    bodies_->kick(b, h * body_force_[b], h * body_torque_[b]);
  bodies_->drift(dt);
  bodies_->apply_hard_stops();
  Vec3* x = grains.position.data();
  Vec3* v = grains.velocity.data();
  Vec3* f = grains.force.data();
  for (std::uint32_t i : fliers_) {
    v[i] += (h * grains.inv_mass[i]) * f[i];
    x[i] += dt * v[i];
    f[i] = grains.mass[i] * settings_.gravity;
    v[i] += (h * grains.inv_mass[i]) * f[i];
  }
  time_ += dt;
  ++step_index_;
  move_walls();
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (walls[w].body >= 0) {
      diag_.wall_force[w].setZero();
      diag_.wall_torque[w].setZero();
    }
  std::fill(diag_.body_contacts.begin(), diag_.body_contacts.end(), 0);
  sum_body_forces();
  for (std::size_t b = 0; b < bodies_->size(); ++b)
    bodies_->kick(b, h * body_force_[b], h * body_torque_[b]);
  if (!sensors_.empty()) sense();
  ++skipped_steps_;
}

// Half kick with the last forces, drift, and the forces reset to gravity for the coming pass,
// in one loop over the grains; returns the largest displacement since the neighbour list's last
// rebuild and the largest speed (for the pair pass). The bodies' half kick follows.
Simulation::Motion Simulation::kick_drift(double dt) {
  const std::size_t n = grains.size();
  const double h = 0.5 * dt;
  Vec3* x = grains.position.data();
  Vec3* v = grains.velocity.data();
  Vec3* w = grains.spin.data();
  Vec3* f = grains.force.data();
  Vec3* t = grains.torque.data();
  const Vec3* ref = neighbours_.reference_position.data();
  const bool have_ref = neighbours_.reference_position.size() == n;
  const Vec3 g = settings_.gravity;
  double d2_max = 0, v2_max = 0;
  int finite = 1;
  // chunks of kGrainChunk slots, each thread its own share first (core/work_ranges.hpp)
  grain_work_.reset(std::uint32_t((n + kGrainChunk - 1) / kGrainChunk), ctx_.threads);
#pragma omp parallel num_threads(ctx_.threads) reduction(max                             \
                                                         : d2_max, v2_max) reduction(min \
                                                                                     : finite)
  for (long c; (c = grain_work_.next(omp_get_thread_num())) >= 0;) {
    const std::size_t i1 = std::min(n, std::size_t(c + 1) * kGrainChunk);
    for (std::size_t i = std::size_t(c) * kGrainChunk; i < i1; ++i) {
      v[i] += (h * grains.inv_mass[i]) * f[i];
      w[i] += (h * grains.inv_inertia[i]) * t[i];  // solid sphere: isotropic, no gyroscopic term
      x[i] += dt * v[i];
      if (!x[i].allFinite()) finite = 0;
      f[i] = grains.mass[i] * g;
      t[i].setZero();
      v2_max = std::max(v2_max, v[i].squaredNorm());
      if (have_ref) d2_max = std::max(d2_max, (x[i] - ref[i]).squaredNorm());
    }
  }
  if (!finite) {
    std::size_t bad = 0;
    while (bad < n && x[bad].allFinite()) ++bad;
    std::ostringstream m;
    m << "unstable at t = " << time_ + dt << " s (step " << step_index_ + 1 << "): grain id "
      << grains.id[bad] << " has a non-finite position (NaN or infinity).";
    throw InstabilityError(m.str());
  }
  for (std::size_t b = 0; bodies_ && b < bodies_->size(); ++b)
    bodies_->kick(b, h * body_force_[b], h * body_torque_[b]);
  return {have_ref ? std::sqrt(d2_max) : std::numeric_limits<double>::infinity(),
          std::sqrt(v2_max)};
}

void Simulation::kick(double h) {
  const std::size_t n = grains.size();
  Vec3* v = grains.velocity.data();
  Vec3* w = grains.spin.data();
  const Vec3* f = grains.force.data();
  const Vec3* t = grains.torque.data();
  grain_work_.reset(std::uint32_t((n + kGrainChunk - 1) / kGrainChunk), ctx_.threads);
#pragma omp parallel num_threads(ctx_.threads)
  for (long c; (c = grain_work_.next(omp_get_thread_num())) >= 0;) {
    const std::size_t i1 = std::min(n, std::size_t(c + 1) * kGrainChunk);
    for (std::size_t i = std::size_t(c) * kGrainChunk; i < i1; ++i) {
      v[i] += (h * grains.inv_mass[i]) * f[i];
      w[i] += (h * grains.inv_inertia[i]) * t[i];  // solid sphere: isotropic, no gyroscopic term
    }
  }
  for (std::size_t b = 0; bodies_ && b < bodies_->size(); ++b)
    bodies_->kick(b, h * body_force_[b], h * body_torque_[b]);
}

void Simulation::move_walls() {
  for (Wall& w : walls) {
    if (w.body < 0) {
      w.move_to(time_);
    } else {
      const std::size_t b = w.body;
      w.place(bodies_->spec(b).com, bodies_->com(b), bodies_->rotation(b), bodies_->velocity(b),
              bodies_->spin(b));
    }
  }
}

void Simulation::check_bodies_in_box() {
  const PeriodicBox& box = settings_.box;
  if (!box.any() || grains.size() == 0) return;
  for (std::size_t b = 0; b < bodies_->size(); ++b) {
    const Vec3 c = bodies_->com(b);
    // the walls reach body_reach_ from the centre of mass; a grain touches them from a radius
    // farther
    const double reach = body_reach_[b] + grain_r_max_;
    int axis = -1;
    for (int a = 0; a < 3 && axis < 0; ++a)
      if (box.periodic[a] && (c[a] - reach < box.lo[a] || c[a] + reach > box.hi[a])) axis = a;
    if (axis < 0) continue;
    // across a face, but harmless while the body is clear of every grain
    if (body_clear_of_grains(b)) continue;
    const char* name = "xyz";
    const bool high = c[axis] + reach > box.hi[axis];
    std::ostringstream m;
    m.precision(6);
    m << "stopped at t = " << time_ << " s (step " << step_index_ << "): body '"
      << bodies_->spec(b).name << "' reaches across the periodic box's face " << name[axis] << " = "
      << (high ? box.hi[axis] : box.lo[axis]) << " m (its walls reach " << body_reach_[b]
      << " m from its centre of mass at " << name[axis] << " = " << c[axis]
      << " m, and a grain touches them from " << grain_r_max_
      << " m farther). Walls, meshes and bodies are not imaged across periodic faces "
         "(docs/scenarios.md, [periodic]): a grain coming back through the opposite face could "
         "land inside the body. Make the patch larger ([periodic] and the bed's region) or the "
         "run shorter.";
    throw InstabilityError(m.str());
  }
}

// The periodic box following a body. A periodic bed has no origin: the same grains wrapped into
// a box moved by any amount along a periodic axis are the same infinite bed, so moving the box
// changes no force. What it changes is where the faces are, and the walls, meshes and bodies,
// which are not imaged, must keep away from them (check_bodies_in_box): a lander bouncing along
// a patch would otherwise soon reach across a face. Grains are wrapped into the moved box at the
// rebuild it triggers (the unwrapped positions do not change: each jump of a period is counted
// in the grain's image); bodies and walls do not move.
bool Simulation::follow_body() {
  PeriodicBox& box = settings_.box;
  const Vec3 c = bodies_->com(std::size_t(settings_.follow));
  bool moved = false;
  for (int a = 0; a < 3; ++a) {
    if (!box.periodic[a]) continue;
    const double length = box.length(a), mid = 0.5 * (box.lo[a] + box.hi[a]);
    if (!(std::abs(c[a] - mid) > kFollowSlack * length)) continue;
    box.lo[a] = c[a] - 0.5 * length;
    box.hi[a] = box.lo[a] + length;
    moved = true;
  }
  if (moved) {
    neighbours_.set_box(box);  // (the lengths, and so the pair space, kept to round-off)
    ctx_.space = neighbours_.space();
  }
  return moved;
}

// Fresh ground. A lander on a periodic patch that hops farther than the patch is long comes down
// on the patch it left, crater and ejecta included (and the ejecta of its images, one a box
// length away in every direction, rain on it: the patch stands for an infinite array of
// landers). On an asteroid it would come down on ground it has not touched. So, with
// [periodic] fresh_bed, once the followed body is a box length from where it last touched the
// ground (along the periodic axes), touches no grain, and is clear of the bed as it was at the
// start (by the skin and a grain diameter, along the open axes, as the ballistic skip wants it),
// the grains are replaced by the start's, translated with the box: the same bed, its springs
// and its static walls' lists (a translation along the periodic axes changes neither the bed
// nor the planes across those axes it rests on). The ejecta of the contact before are gone with
// the old grains, as they would fall behind a lander that flew on.
void Simulation::keep_fresh_bed() {
  if (settings_.follow < 0 || !bodies_)
    throw std::logic_error("keep_fresh_bed: the settings follow no body");
  for (const Wall& w : walls)  // (the scenario reader refuses these, naming the wall)
    if (w.body < 0 && !w.fixed_plane_across(settings_.box.periodic))
      throw std::logic_error("keep_fresh_bed: wall '" + w.name +
                             "' is no fixed plane across the periodic axes");
  fresh_ = std::make_unique<FreshBed>();
  FreshBed& f = *fresh_;
  f.grains = grains;
  f.pairs = neighbours_;
  f.walls = wall_lists_;
  f.meshes = mesh_lists_;
  f.groups = group_lists_;
  f.box_lo = settings_.box.lo;
  f.extent = grain_extent(grains, {});
  if (!(last_touch_ == last_touch_)) last_touch_ = bodies_->com(std::size_t(settings_.follow));
}

void Simulation::note_ground_touch() {
  const std::size_t b = std::size_t(settings_.follow);
  // (contact high above the bed is ejecta on the body, not ground)
  if (diag_.body_contacts[b] > 0 && !body_clear_of(fresh_->extent, b))
    last_touch_ = bodies_->com(b);
}

bool Simulation::bed_refresh_due() {
  const std::size_t b = std::size_t(settings_.follow);
  if (diag_.body_contacts[b] > 0) return false;
  const Vec3 c = bodies_->com(b);
  double d2 = 0, length = 0;
  for (int a = 0; a < 3; ++a)
    if (settings_.box.periodic[a]) {
      d2 += (c[a] - last_touch_[a]) * (c[a] - last_touch_[a]);
      length = std::max(length, settings_.box.length(a));
    }
  return d2 >= length * length && body_clear_of(fresh_->extent, b);  // (false while NaN)
}

void Simulation::refresh_bed() {
  const FreshBed& f = *fresh_;
  Vec3 shift = Vec3::Zero();  // m, the box's move since the start
  for (int a = 0; a < 3; ++a)
    if (settings_.box.periodic[a]) shift[a] = settings_.box.lo[a] - f.box_lo[a];
  grains = f.grains;
  for (Vec3& x : grains.position) x += shift;
  static_cast<PairList&>(neighbours_) = f.pairs;
  grains.wrap_into(settings_.box);
  neighbours_.rebuild(grains, ctx_.threads);  // (the same pairs: their history carried)
  index_ids();
  wall_lists_ = f.walls;
  mesh_lists_ = f.meshes;
  group_lists_ = f.groups;
  for (std::size_t w = 0; w < walls.size(); ++w)  // the bodies' walls: none of these grains
    if (walls[w].body >= 0) {
      wall_lists_[w] = WallContactList{{}, HistoryStore(history_layout())};
      mesh_lists_[w] = MeshContactList{};
    }
  for (std::size_t g = 0; g < groups_.size(); ++g)
    if (walls[groups_[g].walls.front()].body >= 0) group_lists_[g] = GroupContactList{};
  rebuild_wall_and_group_lists();
  rebuild_mesh_lists(grains, walls, settings_.skin, mesh_lists_, ctx_.threads);
  wall_list_drift_ = 0;
  last_rebuild_time_ = time_;
  mark_body_poses();
  compute_forces();
  double v2 = 0;
  for (const Vec3& v : grains.velocity) v2 = std::max(v2, v.squaredNorm());
  last_grain_speed_ = std::sqrt(v2);
  skipping_ = false;
  clear_fliers();
  // once a hop: the next renewal waits for the body to touch the ground again
  last_touch_ = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  ++bed_refreshes_;
}

std::string Simulation::deepest_overlap() const {
  const Particles& p = grains;
  double best = 0;
  std::ostringstream m;
  m.precision(6);
  const auto grain = [&](std::size_t i) {
    std::ostringstream g;
    g.precision(6);
    g << "grain id " << p.id[i] << " (radius " << p.radius[i] << " m at (" << p.position[i].x()
      << ", " << p.position[i].y() << ", " << p.position[i].z() << ") m, " << p.velocity[i].norm()
      << " m/s)";
    return g.str();
  };
  const NeighbourList& nl = neighbours_;
  for (std::size_t i = 0; i + 1 < nl.row_start.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const std::uint32_t j = nl.partner[k];
      const double d = nl.space().displacement(p.position[i], p.position[j]).norm();
      const double ratio = (p.radius[i] + p.radius[j] - d) / std::min(p.radius[i], p.radius[j]);
      if (ratio <= best) continue;
      best = ratio;
      m.str("");
      m << "; the deepest: " << grain(i) << " and " << grain(j) << ", centres " << d << " m apart";
    }
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    const auto note = [&](std::size_t i, double distance) {
      const double ratio = (p.radius[i] - distance) / p.radius[i];
      if (ratio <= best) return;
      best = ratio;
      m.str("");
      m << "; the deepest: " << grain(i) << " against wall '" << wall.name << "', its centre "
        << distance << " m from the surface";
    };
    if (wall.shape == WallShape::kMesh) {
      if (w >= mesh_lists_.size() || !wall.mesh) continue;
      const MeshContactList& l = mesh_lists_[w];
      const Mat3 to_local = wall.frame.transpose();
      for (std::size_t k = 0; k < l.grain.size(); ++k) {
        const std::uint32_t i = l.grain[k];
        MeshContactPoint mc[kMaxMeshContacts];
        const int count = mesh_contacts(
            *wall.mesh, to_local * (p.position[i] - wall.origin), p.radius[i] + settings_.skin,
            l.cand.data() + l.cand_start[k], l.cand_start[k + 1] - l.cand_start[k], mc);
        for (int c = 0; c < count; ++c) note(i, mc[c].distance);
      }
    } else if (w < wall_lists_.size()) {
      for (std::uint32_t i : wall_lists_[w].grain) note(i, wall.closest(p.position[i]).distance);
    }
  }
  return m.str();
}

// Each list on its own trigger (the Verlet skin criterion): the neighbour list once a grain may
// have closed the skin against another grain, 2 d > skin; the wall and mesh candidate lists
// once a grain and a wall together may have, d_w + wall motion > skin, where d_w bounds the
// grains' displacement since those lists were built: the neighbour list's d plus, by the
// triangle inequality, d at the wall lists' rebuild and d at each neighbour rebuild since. A body
// moving above the bed rebuilds only its walls'.
void Simulation::update_lists(double max_displacement) {
  double wall_move = body_wall_displacement();
  for (const Wall& w : walls)
    if (w.body < 0)
      wall_move = std::max(wall_move, w.displacement_bound(last_rebuild_time_, time_));
  const double skin = settings_.skin;
  if (settings_.rebuild_every_step) wall_move = 2 * skin;  // both triggers fire
  if (2.0 * max_displacement > skin || settings_.rebuild_every_step || box_moved_) {
    // a grain wrapped across a periodic face jumped by a period: the wall and mesh lists, built
    // on positions, follow it
    if (grains.wrap_into(settings_.box) || box_moved_) wall_move = 2 * skin;
    box_moved_ = false;
    neighbours_.rebuild(grains, ctx_.threads);
    wall_list_drift_ += max_displacement;
    max_displacement = 0;
  }
  if (wall_list_drift_ + max_displacement + wall_move <= skin) return;
  rebuild_wall_and_group_lists();
  rebuild_mesh_lists(grains, walls, skin, mesh_lists_, ctx_.threads);
  // from here |x - x_now| <= d + d_now, d measured from the neighbour list's reference
  wall_list_drift_ = max_displacement;
  last_rebuild_time_ = time_;
  mark_body_poses();
}

// The forces from scratch (at the start and after a restore): gravity, then the passes.
void Simulation::compute_forces() {
  double v2_max = 0;
  for (std::size_t i = 0; i < grains.size(); ++i) {
    grains.force[i] = grains.mass[i] * settings_.gravity;
    grains.torque[i].setZero();
    v2_max = std::max(v2_max, grains.velocity[i].squaredNorm());
  }
  ctx_.pair_gap_reach = std::sqrt(v2_max) * settings_.dt;
  pair_contacts();
  wall_contacts(false);
  wall_contacts(true);
  if (bodies_) sum_body_forces();
}

void Simulation::pair_contacts() {
  const PassStats ps = pair_pass_(grains, neighbours_, ctx_);
  diag_.contacts = ps.contacts;
  diag_.max_overlap_ratio = ps.max_overlap_ratio;
}

// The analytic walls (`meshes` false, first) or the meshes, wall by wall: the grains' forces
// and each wall's force and torque; timed apart, since the mesh share is what the mesh
// benchmark reports.
void Simulation::wall_contacts(bool meshes) {
  if (!meshes) {
    diag_.wall_contacts = 0;
    contact_records_.clear();
    if (record_contacts_) thread_records_.assign(ctx_.threads, {});
    // the analytic walls of no group, all in one pass (each grain's in wall order), then the
    // groups
    standalone_walls_.clear();
    for (std::size_t w = 0; w < walls.size(); ++w)
      if (walls[w].shape != WallShape::kMesh && group_of_wall_[w] < 0) {
        standalone_walls_.push_back(std::uint32_t(w));
        diag_.wall_force[w].setZero();
        diag_.wall_torque[w].setZero();
      }
    PassContext wctx = ctx_;
    wctx.records = record_contacts_ ? thread_records_.data() : nullptr;
    wctx.wall_scratch = &wall_scratch_;
    wall_contact_count_.assign(walls.size(), 0);
    const PassStats ws = wall_pass_(
        grains, walls, standalone_walls_.data(), standalone_walls_.size(), wall_lists_, wctx,
        diag_.wall_force.data(), diag_.wall_torque.data(), wall_contact_count_.data());
    std::fill(diag_.body_contacts.begin(), diag_.body_contacts.end(), 0);
    for (std::uint32_t w : standalone_walls_)
      if (walls[w].body >= 0) diag_.body_contacts[walls[w].body] += wall_contact_count_[w];
    if (record_contacts_) {
      for (auto& part : thread_records_) {
        contact_records_.insert(contact_records_.end(), part.begin(), part.end());
        part.clear();
      }
      // by wall, then grain slot, whichever thread took which chunk
      std::sort(contact_records_.begin(), contact_records_.end(),
                [](const ContactRecord& a, const ContactRecord& b) {
                  return a.wall != b.wall ? a.wall < b.wall : a.grain < b.grain;
                });
    }
    diag_.wall_contacts += ws.contacts;
    diag_.max_overlap_ratio = std::max(diag_.max_overlap_ratio, ws.max_overlap_ratio);
  }
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if ((walls[w].shape == WallShape::kMesh) != meshes) continue;
    if (const int g = group_of_wall_[w]; g >= 0) {  // walls acting as one surface: one pass
      if (groups_[g].walls.front() == w) group_pass(std::size_t(g), ctx_);
      continue;
    }
    if (!meshes) continue;  // done above
    diag_.wall_force[w].setZero();
    diag_.wall_torque[w].setZero();
    const bool record = record_contacts_ && walls[w].body >= 0;
    PassContext wctx = ctx_;
    wctx.records = record ? thread_records_.data() : nullptr;
    wctx.wall_scratch = &wall_scratch_;
    const PassStats ws = mesh_pass_(grains, walls[w], mesh_lists_[w], wctx, diag_.wall_force[w],
                                    diag_.wall_torque[w]);
    if (record) {
      const std::size_t first = contact_records_.size();
      for (auto& part : thread_records_) {
        for (ContactRecord& r : part) r.wall = std::uint32_t(w);
        contact_records_.insert(contact_records_.end(), part.begin(), part.end());
        part.clear();
      }
      // by grain slot, whichever thread took which chunk (a grain's own contacts with a mesh
      // come from one thread, in order)
      std::stable_sort(
          contact_records_.begin() + first, contact_records_.end(),
          [](const ContactRecord& a, const ContactRecord& b) { return a.grain < b.grain; });
    }
    diag_.wall_contacts += ws.contacts;
    if (walls[w].body >= 0) diag_.body_contacts[walls[w].body] += ws.contacts;
    diag_.max_overlap_ratio = std::max(diag_.max_overlap_ratio, ws.max_overlap_ratio);
  }
  if (meshes && record_contacts_ && !groups_.empty())  // a group's records came at its first wall
    std::stable_sort(
        contact_records_.begin(), contact_records_.end(),
        [](const ContactRecord& a, const ContactRecord& b) { return a.wall < b.wall; });
}

// Each body: its walls' contact forces in wall order (deterministic), the torque moved from
// each wall's origin to the centre of mass; then gravity, thrusters and the joints' axial forces
// (last: a locked spring carries the others' load).
void Simulation::sum_body_forces() {
  for (std::size_t b = 0; b < bodies_->size(); ++b) {
    diag_.body_force[b].setZero();
    diag_.body_torque[b].setZero();
  }
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const int b = walls[w].body;
    if (b < 0) continue;
    diag_.body_force[b] += diag_.wall_force[w];
    diag_.body_torque[b] +=
        diag_.wall_torque[w] + (walls[w].origin - bodies_->com(b)).cross(diag_.wall_force[w]);
  }
  for (std::size_t b = 0; b < bodies_->size(); ++b) {
    const BodySpec& spec = bodies_->spec(b);
    body_force_[b] =
        diag_.body_force[b] + (spec.gravity ? spec.mass * settings_.gravity : Vec3::Zero().eval());
    body_torque_[b] = diag_.body_torque[b];
  }
  for (Vec3& f : diag_.body_floor_force) f.setZero();
  for (FloorContact& fc : floors_) {
    const std::size_t b = std::size_t(fc.body);
    floor_contact_pass(fc, walls[fc.wall], bodies_->com(b), bodies_->rotation(b),
                       bodies_->velocity(b), bodies_->spin(b), 1.0 / bodies_->spec(b).mass,
                       bodies_->inertia_world(b).inverse(), settings_.dt);
    diag_.body_floor_force[b] += fc.force;
    diag_.body_force[b] += fc.force;
    diag_.body_torque[b] += fc.torque;
    body_force_[b] += fc.force;
    body_torque_[b] += fc.torque;
  }
  bodies_->add_thruster_forces(time_, diag_.body_force, body_force_, body_torque_);
  bodies_->add_joint_forces(body_force_, body_torque_, settings_.dt);
}

namespace {
template <class T>
std::size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

std::vector<std::pair<std::string, std::size_t>> Simulation::memory_breakdown() const {
  const Particles& p = grains;
  std::size_t wall_lists = 0, mesh_lists = 0;
  for (const WallContactList& l : wall_lists_) wall_lists += bytes(l.grain) + l.history.bytes();
  for (const MeshContactList& l : mesh_lists_)
    mesh_lists += bytes(l.grain) + bytes(l.cand_start) + bytes(l.cand) + bytes(l.slots);
  const NeighbourList& nl = neighbours_;
  return {
      {"grains: position, velocity, spin, force, torque",
       bytes(p.position) + bytes(p.velocity) + bytes(p.spin) + bytes(p.force) + bytes(p.torque)},
      {"grains: radius, mass, 1/mass, 1/inertia, material, id",
       bytes(p.radius) + bytes(p.mass) + bytes(p.inv_mass) + bytes(p.inv_inertia) +
           bytes(p.material) + bytes(p.id)},
      {"neighbour list: rows and partners", bytes(nl.row_start) + bytes(nl.partner)},
      {"neighbour list: contact history", nl.history.bytes()},
      {"neighbour list: reference positions, slabs",
       bytes(nl.reference_position) + bytes(nl.slab_start) + bytes(nl.slab_rows)},
      {"wall candidate lists", wall_lists},
      {"mesh candidate lists", mesh_lists},
  };
}

// The contacts of group g's walls, one per feature of their union surface (walls/wall_groups.hpp):
// each member's force and torque, and its records sorted by wall, then grain.
void Simulation::group_pass(std::size_t g, const PassContext& ctx) {
  const WallGroup& group = groups_[g];
  for (std::uint32_t w : group.walls) {
    diag_.wall_force[w].setZero();
    diag_.wall_torque[w].setZero();
  }
  const bool record = record_contacts_ && walls[group.walls.front()].body >= 0;
  PassContext gctx = ctx;
  gctx.records = record ? thread_records_.data() : nullptr;
  gctx.wall_scratch = &wall_scratch_;
  const PassStats gs = group_pass_(grains, walls, group, group_lists_[g], gctx,
                                   diag_.wall_force.data(), diag_.wall_torque.data());
  if (record) {
    const std::size_t first = contact_records_.size();
    for (auto& part : thread_records_) {
      contact_records_.insert(contact_records_.end(), part.begin(), part.end());
      part.clear();
    }
    // one record per wall and grain, whichever thread took which chunk
    std::sort(contact_records_.begin() + first, contact_records_.end(),
              [](const ContactRecord& a, const ContactRecord& b) {
                return a.wall != b.wall ? a.wall < b.wall : a.grain < b.grain;
              });
  }
  diag_.wall_contacts += gs.contacts;
  // a group's walls are one body's, or move by prescribed motion (walls/wall_groups.hpp)
  if (const int b = walls[group.walls.front()].body; b >= 0) diag_.body_contacts[b] += gs.contacts;
  diag_.max_overlap_ratio = std::max(diag_.max_overlap_ratio, gs.max_overlap_ratio);
}

double Simulation::kinetic_energy() const {
  double e = bodies_ ? bodies_->kinetic_energy() : 0.0;
  for (std::size_t i = 0; i < grains.size(); ++i)
    if (!grains.fixed(i))  // (at rest, of infinite inertia)
      e += 0.5 * grains.mass[i] * grains.velocity[i].squaredNorm() +
           0.5 / grains.inv_inertia[i] * grains.spin[i].squaredNorm();
  return e;
}

CheckpointState Simulation::checkpoint(const std::string& scenario_toml) const {
  CheckpointState s;
  s.time = time_;
  s.step = step_index_;
  s.scenario_toml = scenario_toml;
  s.threads = settings_.threads;
  s.last_grain_speed = last_grain_speed_;
  if (skipping_) s.skip_fliers = fliers_;
  s.has_fresh_bed = fresh_ != nullptr;
  s.fresh_bed_touch = last_touch_;
  s.bed_refreshes = bed_refreshes_;
  s.skipping = skipping_;
  s.has_box = settings_.box.any();
  s.box_lo = settings_.box.lo;
  s.box_hi = settings_.box.hi;
  s.particles = grains;
  s.skin = settings_.skin;
  s.last_rebuild_time = last_rebuild_time_;
  s.wall_list_drift = wall_list_drift_;
  s.pairs = neighbours_;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    s.walls.push_back({walls[w].name, wall_lists_[w]});
    if (walls[w].shape == WallShape::kMesh) s.meshes.push_back({walls[w].name, mesh_lists_[w]});
  }
  for (std::size_t g = 0; g < groups_.size(); ++g)
    s.groups.push_back({walls[groups_[g].walls.front()].name, group_lists_[g]});
  for (std::size_t k = 0; bodies_ && k < bodies_->size(); ++k) {
    BodyRecord r{bodies_->state(k),    body_force_[k],   body_torque_[k],  diag_.body_force[k],
                 diag_.body_torque[k], body_com_ref_[k], body_rot_ref_[k], {}};
    for (const FloorContact& fc : floors_)
      if (fc.body == int(k)) r.floor_history.push_back(fc.history);
    s.bodies.push_back({bodies_->spec(k).name, std::move(r)});
  }
  for (std::size_t j = 0; bodies_ && j < bodies_->joints().size(); ++j)
    s.joints.push_back({bodies_->joints()[j].name, bodies_->joint_state(j)});
  for (const Imu& imu : sensors_) s.sensors.push_back({imu.spec().name, imu.state});
  return s;
}

bool Simulation::restore_lists_and_bodies(const CheckpointState& s) {
  // each mesh, group, body and joint by its name, in order; the indices must fit this run's
  // grains, meshes and groups (an edited file under the same name does not); the wall lists
  // are already in place
  std::size_t mesh = 0;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const WallContactList& l = wall_lists_[w];
    if (l.history.size() != l.grain.size() || (!l.grain.empty() && l.grain.back() >= grains.size()))
      return false;
    if (walls[w].shape != WallShape::kMesh) continue;
    if (mesh >= s.meshes.size() || s.meshes[mesh].name != walls[w].name ||
        !s.meshes[mesh].state.fits(grains.size(), walls[w].mesh->mesh.triangles.size()))
      return false;
    mesh_lists_[w] = s.meshes[mesh++].state;
  }
  if (mesh != s.meshes.size() || s.groups.size() != groups_.size()) return false;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    if (s.groups[g].name != walls[groups_[g].walls.front()].name ||
        !s.groups[g].state.fits(grains.size(), groups_[g].walls.size()))
      return false;
    group_lists_[g] = s.groups[g].state;
  }
  const std::size_t nb = bodies_ ? bodies_->size() : 0, nj = bodies_ ? bodies_->joints().size() : 0;
  if (s.bodies.size() != nb || s.joints.size() != nj) return false;
  for (std::size_t k = 0; k < nb; ++k) {
    if (s.bodies[k].name != bodies_->spec(k).name) return false;
    const BodyRecord& b = s.bodies[k].state;
    bodies_->set_state(k, b.motion);
    body_force_[k] = b.force;
    body_torque_[k] = b.torque;
    diag_.body_force[k] = b.contact_force;
    diag_.body_torque[k] = b.contact_torque;
    body_com_ref_[k] = b.com_at_rebuild;
    body_rot_ref_[k] = b.rotation_at_rebuild;
    std::size_t f = 0;  // this body's floors, in order (a checkpoint without them: none begun)
    for (FloorContact& fc : floors_)
      if (fc.body == int(k) && f < b.floor_history.size()) fc.history = b.floor_history[f++];
  }
  for (std::size_t j = 0; j < nj; ++j) {
    if (s.joints[j].name != bodies_->joints()[j].name) return false;
    bodies_->set_joint_state(j, s.joints[j].state);
  }
  return true;
}

void Simulation::restore(const CheckpointState& s) {
  if (s.particles.size() != grains.size())
    throw InputError("checkpoint has " + std::to_string(s.particles.size()) +
                     " grains, the scenario " + std::to_string(grains.size()));
  grains = s.particles;  // in the checkpoint's slot order
  index_ids();
  grain_r_max_ = grains.size() ? *std::max_element(grains.radius.begin(), grains.radius.end()) : 0;
  time_ = s.time;
  last_grain_speed_ = s.last_grain_speed;
  step_index_ = s.step;
  last_rebuild_time_ = s.last_rebuild_time;
  wall_list_drift_ = s.wall_list_drift;
  if (s.pairs.history.layout() != neighbours_.history.layout())
    throw InputError("checkpoint's contact history keeps " + s.pairs.history.layout().names() +
                     ", the scenario's sub-models " + neighbours_.history.layout().names());
  neighbours_.configure(grains.radius, settings_.skin);
  if (settings_.follow >= 0 && s.has_box) {
    // where the box had followed its body to (a checkpoint of another box, e.g. a bed settled
    // in one of other lengths, keeps the scenario's)
    PeriodicBox moved = settings_.box;
    bool same = true;
    for (int a = 0; a < 3; ++a) {
      if (!moved.periodic[a]) continue;
      moved.lo[a] = s.box_lo[a];
      moved.hi[a] = s.box_hi[a];
      same = same &&
             std::abs(moved.length(a) - settings_.box.length(a)) <= 1e-9 * settings_.box.length(a);
    }
    if (same) {
      settings_.box = moved;
      neighbours_.set_box(moved);
      ctx_.space = neighbours_.space();
    }
  }
  static_cast<PairList&>(neighbours_) = s.pairs;
  neighbours_.assign_slabs();
  move_walls();
  wall_lists_.assign(walls.size(), {});
  mesh_lists_.assign(walls.size(), {});
  group_lists_.assign(groups_.size(), {});
  bool walls_match = s.walls.size() == walls.size();
  for (std::size_t w = 0; walls_match && w < walls.size(); ++w)
    walls_match = s.walls[w].name == walls[w].name;
  if (walls_match && bodies_ && s.bodies.empty())
    walls_match = false;  // a bed checkpoint reused under bodies: the bodies start afresh
  if (walls_match) {
    for (std::size_t w = 0; w < walls.size(); ++w) {
      WallContactList& l = wall_lists_[w] = s.walls[w].state;
      if (l.history.layout() == history_layout()) continue;
      if (l.history.size() > 0)
        throw InputError("checkpoint's contact history of wall '" + walls[w].name + "' keeps " +
                         l.history.layout().names() + ", the scenario's sub-models " +
                         history_layout().names());
      l.history.relayout(history_layout());
    }
    if (!restore_lists_and_bodies(s))
      throw InputError("checkpoint", "lists", "",
                       "the checkpoint's mesh or wall-group contact lists, bodies or joints do "
                       "not fit this scenario's mesh walls, wall groups, bodies and joints");
    move_walls();  // bodies' walls to the restored poses
  } else {
    // A bed reused under other walls: grain-grain history is kept, wall lists start afresh.
    rebuild_wall_and_group_lists();
    rebuild_mesh_lists(grains, walls, settings_.skin, mesh_lists_, ctx_.threads);
    wall_list_drift_ = neighbours_.max_displacement(grains);
    last_rebuild_time_ = time_;
    mark_body_poses();
    compute_forces();
  }
  restore_sensors(s);
  if (fresh_ && s.has_fresh_bed) {
    last_touch_ = s.fresh_bed_touch;
    bed_refreshes_ = s.bed_refreshes;
  }
  // a skip under way goes on with the grains it moves (their pairs are the restored list's)
  skipping_ = s.skipping;
  fliers_ = s.skip_fliers;
  if (std::any_of(fliers_.begin(), fliers_.end(),
                  [&](std::uint32_t i) { return i >= grains.size(); }))
    throw InputError("checkpoint", "skip_fliers", "",
                     "a grain slot beyond the checkpoint's grains");
  if (!fliers_.empty()) mark_fliers();
  grain_box_valid_ = false;
}

}  // namespace regolith
