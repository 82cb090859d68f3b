#include "sim/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "sim/force_passes.hpp"

namespace regolith {

namespace {
// Grains per chunk of the integration loops (a few microseconds of work each).
constexpr int kGrainChunk = 4096;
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
  bond_reach_ = max_range * max_radius;
  pair_pass_ = pair_pass_for(pair_table_);
  wall_pass_ = wall_pass_for(pair_table_);
  mesh_pass_ = mesh_pass_for(pair_table_);
  group_pass_ = group_pass_for(pair_table_);
  ctx_ = PassContext{pair_table_.data(), materials_.size(), settings_.dt, settings_.threads};
  ctx_.bond_reach = bond_reach_;
  if (bond_reach_ > 0 && 2 * bond_reach_ >= settings_.skin)
    throw InputError("contact", "cohesion_range", std::to_string(max_range),
                     "a bond's range (" + std::to_string(bond_reach_) +
                         " m for the largest grain) must be below half the Verlet skin (" +
                         std::to_string(settings_.skin) + " m): lower it or raise timestep.skin");
  neighbours_.configure(grains.radius, settings_.skin);
  diag_.wall_force.assign(walls.size(), Vec3::Zero());
  diag_.wall_torque.assign(walls.size(), Vec3::Zero());
  groups_ = find_wall_groups(walls);
  group_of_wall_.assign(walls.size(), -1);
  for (std::size_t g = 0; g < groups_.size(); ++g)
    for (std::uint32_t w : groups_[g].walls) group_of_wall_[w] = int(g);
  index_ids();
}

void Simulation::rebuild_wall_and_group_lists() {
  rebuild_wall_lists(grains, walls, settings_.skin, wall_lists_, settings_.threads);
  rebuild_group_lists(groups_, wall_lists_, group_lists_);
}

void Simulation::attach_bodies(std::unique_ptr<RigidBodies> bodies) {
  bodies_ = std::move(bodies);
  const std::size_t nb = bodies_ ? bodies_->size() : 0;
  body_force_.assign(nb, Vec3::Zero());
  body_torque_.assign(nb, Vec3::Zero());
  diag_.body_force.assign(nb, Vec3::Zero());
  diag_.body_torque.assign(nb, Vec3::Zero());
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
}

void Simulation::initialize() {
  move_walls();
  neighbours_.rebuild(grains, settings_.threads);
  rebuild_wall_and_group_lists();
  rebuild_mesh_lists(grains, walls, settings_.skin, mesh_lists_, settings_.threads);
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
  const double dt = settings_.dt;
  const Motion motion = stage(Stage::kKickDrift, [&] { return kick_drift(dt); });
  if (bodies_) {
    stage(Stage::kBodies, [&] { bodies_->drift(dt); });
    stage(Stage::kHardStops, [&] { bodies_->apply_hard_stops(); });
  }
  time_ += dt;
  ++step_index_;
  stage(Stage::kWalls, [&] { move_walls(); });
  stage(Stage::kLists, [&] {
    update_lists(motion.max_displacement);
    if (settings_.resort_every > 0 && step_index_ % settings_.resort_every == 0) resort();
  });
  ctx_.pair_gap_reach = motion.max_speed * dt;  // two grains close at most at twice the speed
  stage(Stage::kPairs, [&] { pair_contacts(); });
  stage(Stage::kWallContacts, [&] { wall_contacts(false); });
  stage(Stage::kMeshContacts, [&] { wall_contacts(true); });
  if (bodies_) stage(Stage::kBodySums, [&] { sum_body_forces(); });
  stage(Stage::kKick, [&] { kick(0.5 * dt); });
  if (!(diag_.max_overlap_ratio <= settings_.max_overlap_ratio)) {
    std::ostringstream m;
    m << "unstable at t = " << time_ << " s (step " << step_index_ << "): maximum overlap is "
      << diag_.max_overlap_ratio * 100 << "% of a grain radius (bound "
      << settings_.max_overlap_ratio * 100
      << "%). The time step is too large for the stiffness or k_n too small for the speeds.";
    throw InstabilityError(m.str());
  }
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
#pragma omp parallel for num_threads(settings_.threads) schedule(static) \
    reduction(max                                                        \
              : d2_max, v2_max) reduction(min                            \
                                          : finite)
  for (std::size_t i = 0; i < n; ++i) {
    v[i] += (h * grains.inv_mass[i]) * f[i];
    w[i] += (h * grains.inv_inertia[i]) * t[i];  // solid sphere: isotropic, no gyroscopic term
    x[i] += dt * v[i];
    if (!x[i].allFinite()) finite = 0;
    f[i] = grains.mass[i] * g;
    t[i].setZero();
    v2_max = std::max(v2_max, v[i].squaredNorm());
    if (have_ref) d2_max = std::max(d2_max, (x[i] - ref[i]).squaredNorm());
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
#pragma omp parallel for num_threads(settings_.threads) schedule(dynamic, kGrainChunk)
  for (std::size_t i = 0; i < n; ++i) {
    v[i] += (h * grains.inv_mass[i]) * f[i];
    w[i] +=
        (h * grains.inv_inertia[i]) * t[i];  // solid sphere: isotropic inertia, no gyroscopic term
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
  if (2.0 * max_displacement > skin || settings_.rebuild_every_step) {
    neighbours_.rebuild(grains, settings_.threads);
    wall_list_drift_ += max_displacement;
    max_displacement = 0;
  }
  if (wall_list_drift_ + max_displacement + wall_move <= skin) return;
  rebuild_wall_and_group_lists();
  rebuild_mesh_lists(grains, walls, skin, mesh_lists_, settings_.threads);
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
    if (record_contacts_) thread_records_.assign(settings_.threads, {});
  }
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if ((walls[w].shape == WallShape::kMesh) != meshes) continue;
    if (const int g = group_of_wall_[w]; g >= 0) {  // walls acting as one surface: one pass
      if (groups_[g].walls.front() == w) group_pass(std::size_t(g), ctx_);
      continue;
    }
    diag_.wall_force[w].setZero();
    diag_.wall_torque[w].setZero();
    const bool record = record_contacts_ && walls[w].body >= 0;
    PassContext wctx = ctx_;
    wctx.records = record ? thread_records_.data() : nullptr;
    wctx.wall_scratch = &wall_scratch_;
    const PassStats ws = meshes ? mesh_pass_(grains, walls[w], mesh_lists_[w], wctx,
                                             diag_.wall_force[w], diag_.wall_torque[w])
                                : wall_pass_(grains, walls[w], wall_lists_[w], wctx,
                                             diag_.wall_force[w], diag_.wall_torque[w]);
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
    diag_.max_overlap_ratio = std::max(diag_.max_overlap_ratio, ws.max_overlap_ratio);
  }
  if (meshes && record_contacts_ && !groups_.empty())  // a group's records came at its first wall
    std::stable_sort(
        contact_records_.begin(), contact_records_.end(),
        [](const ContactRecord& a, const ContactRecord& b) { return a.wall < b.wall; });
}

// Each body: its walls' contact forces in wall order (deterministic), the torque moved from
// each wall's origin to the centre of mass; then gravity and the joints' axial forces.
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
  bodies_->add_joint_forces(body_force_, body_torque_);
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
  for (const WallContactList& l : wall_lists_) wall_lists += bytes(l.grain) + bytes(l.history);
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
      {"neighbour list: contact history", bytes(nl.history)},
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
  diag_.max_overlap_ratio = std::max(diag_.max_overlap_ratio, gs.max_overlap_ratio);
}

double Simulation::kinetic_energy() const {
  double e = bodies_ ? bodies_->kinetic_energy() : 0.0;
  for (std::size_t i = 0; i < grains.size(); ++i)
    e += 0.5 * grains.mass[i] * grains.velocity[i].squaredNorm() +
         0.5 / grains.inv_inertia[i] * grains.spin[i].squaredNorm();
  return e;
}

namespace {
constexpr std::size_t kBodyStateDoubles = 3 + 9 + 3 + 3 + 3 + 3 + 3 + 3 + 3 + 9;
constexpr std::size_t kSlotDoubles = 11;  // normal xyz, then the ContactHistory fields

// Contact slots of mesh or group lists as flat doubles, kSlotDoubles per slot, and back into
// rows already sized (`in` has been checked to hold rows.size() rows of K slots).
template <std::size_t K>
void put_slots(const std::vector<std::array<MeshContactSlot, K>>& rows, std::vector<double>& out) {
  for (const auto& row : rows)
    for (const MeshContactSlot& q : row) {
      const ContactHistory& h = q.history;
      out.insert(out.end(),
                 {q.normal.x(), q.normal.y(), q.normal.z(), h.tangential_spring.x(),
                  h.tangential_spring.y(), h.tangential_spring.z(), h.rolling_spring.x(),
                  h.rolling_spring.y(), h.rolling_spring.z(), h.twisting_spring, h.closing_speed});
    }
}
template <std::size_t K>
void get_slots(const std::vector<double>& in, std::vector<std::array<MeshContactSlot, K>>& rows) {
  const double* q = in.data();
  for (auto& row : rows)
    for (MeshContactSlot& slot : row) {
      slot.normal = Vec3(q[0], q[1], q[2]);
      slot.history.tangential_spring = Vec3(q[3], q[4], q[5]);
      slot.history.rolling_spring = Vec3(q[6], q[7], q[8]);
      slot.history.twisting_spring = q[9];
      slot.history.closing_speed = q[10];
      q += kSlotDoubles;
    }
}
}  // namespace

CheckpointState Simulation::checkpoint(const std::string& scenario_toml) const {
  CheckpointState s;
  s.time = time_;
  s.step = step_index_;
  s.scenario_toml = scenario_toml;
  s.threads = settings_.threads;
  s.particles = grains;
  s.skin = settings_.skin;
  s.last_rebuild_time = last_rebuild_time_;
  s.extra["lists/wall_list_drift"] = {wall_list_drift_};
  s.reference_position = neighbours_.reference_position;
  s.row_start = neighbours_.row_start;
  s.partner = neighbours_.partner;
  s.history = neighbours_.history;
  s.walls.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    s.walls[w].wall_name = walls[w].name;
    s.walls[w].grain = wall_lists_[w].grain;
    s.walls[w].history = wall_lists_[w].history;
    if (walls[w].shape != WallShape::kMesh) continue;
    // mesh candidate lists and contact slots, as flat doubles (indices are exact in a double)
    const MeshContactList& m = mesh_lists_[w];
    const std::string key = "mesh/" + walls[w].name + "/";
    s.extra[key + "grain"].assign(m.grain.begin(), m.grain.end());
    s.extra[key + "cand_start"].assign(m.cand_start.begin(), m.cand_start.end());
    s.extra[key + "cand"].assign(m.cand.begin(), m.cand.end());
    put_slots(m.slots, s.extra[key + "slots"]);
  }
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    // group candidate lists and contact slots, under the name of the group's first wall
    const GroupContactList& l = group_lists_[g];
    const std::string key = "group/" + walls[groups_[g].walls.front()].name + "/";
    s.extra[key + "grain"].assign(l.grain.begin(), l.grain.end());
    s.extra[key + "member_start"].assign(l.member_start.begin(), l.member_start.end());
    s.extra[key + "member"].assign(l.member.begin(), l.member.end());
    put_slots(l.slots, s.extra[key + "slots"]);
  }
  if (bodies_) {
    // per body: pose, velocities, the last pass's forces and the pose at the last rebuild
    std::vector<double>& b = s.extra["bodies/state"];
    auto push = [&](const auto& m) { b.insert(b.end(), m.data(), m.data() + m.size()); };
    for (std::size_t k = 0; k < bodies_->size(); ++k) {
      const BodyState st = bodies_->state(k);
      push(st.com);
      push(st.basis);
      push(st.velocity);
      push(st.spin);
      push(body_force_[k]);
      push(body_torque_[k]);
      push(diag_.body_force[k]);
      push(diag_.body_torque[k]);
      push(body_com_ref_[k]);
      push(body_rot_ref_[k]);
    }
    s.extra["bodies/hard_stops"] = {double(bodies_->hard_stops())};
  }
  return s;
}

bool Simulation::restore_bodies_and_meshes(const CheckpointState& s) {
  bool ok = true;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (walls[w].shape != WallShape::kMesh) continue;
    const std::string key = "mesh/" + walls[w].name + "/";
    auto get = [&](const char* k) -> const std::vector<double>* {
      auto it = s.extra.find(key + k);
      return it == s.extra.end() ? nullptr : &it->second;
    };
    const auto *grain = get("grain"), *start = get("cand_start"), *cand = get("cand"),
               *slots = get("slots");
    if (!grain || !start || !cand || !slots || start->size() != grain->size() + 1 ||
        slots->size() != grain->size() * kMaxMeshContacts * kSlotDoubles || start->front() != 0 ||
        start->back() != double(cand->size())) {
      ok = false;
      continue;
    }
    // the indices must fit this run's grains and this mesh (an edited file under the same name)
    const double n_tri = double(walls[w].mesh->mesh.triangles.size());
    bool fits = std::is_sorted(start->begin(), start->end());
    for (double g : *grain) fits = fits && g >= 0 && g < double(grains.size());
    for (double c : *cand) fits = fits && c >= 0 && c < n_tri;
    if (!fits) {
      ok = false;
      continue;
    }
    MeshContactList& m = mesh_lists_[w];
    m.grain.assign(grain->begin(), grain->end());
    m.cand_start.assign(start->begin(), start->end());
    m.cand.assign(cand->begin(), cand->end());
    m.slots.resize(m.grain.size());
    get_slots(*slots, m.slots);
  }
  if (bodies_) {
    auto it = s.extra.find("bodies/state");
    if (it == s.extra.end() || it->second.size() != bodies_->size() * kBodyStateDoubles)
      return false;
    const double* q = it->second.data();
    auto vec = [&]() {
      const Vec3 v(q[0], q[1], q[2]);
      q += 3;
      return v;
    };
    auto mat = [&]() {
      Mat3 m = Eigen::Map<const Mat3>(q);  // column-major, as written
      q += 9;
      return m;
    };
    for (std::size_t k = 0; k < bodies_->size(); ++k) {
      BodyState st;
      st.com = vec();
      st.basis = mat();
      st.velocity = vec();
      st.spin = vec();
      bodies_->set_state(k, st);
      body_force_[k] = vec();
      body_torque_[k] = vec();
      diag_.body_force[k] = vec();
      diag_.body_torque[k] = vec();
      body_com_ref_[k] = vec();
      body_rot_ref_[k] = mat();
    }
    auto hs = s.extra.find("bodies/hard_stops");
    if (hs != s.extra.end() && hs->second.size() == 1) bodies_->set_hard_stops(int(hs->second[0]));
  }
  return ok;
}

bool Simulation::restore_groups(const CheckpointState& s) {
  group_lists_.assign(groups_.size(), {});
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const std::string key = "group/" + walls[groups_[g].walls.front()].name + "/";
    auto get = [&](const char* k) -> const std::vector<double>* {
      auto it = s.extra.find(key + k);
      return it == s.extra.end() ? nullptr : &it->second;
    };
    const auto *grain = get("grain"), *start = get("member_start"), *member = get("member"),
               *slots = get("slots");
    if (!grain || !start || !member || !slots || start->size() != grain->size() + 1 ||
        slots->size() != grain->size() * kMaxGroupContacts * kSlotDoubles || start->front() != 0 ||
        start->back() != double(member->size()))
      return false;
    // the indices must fit this run's grains and this group (another group under the same name)
    bool fits = std::is_sorted(start->begin(), start->end());
    for (double i : *grain) fits = fits && i >= 0 && i < double(grains.size());
    for (double m : *member) fits = fits && m >= 0 && m < double(groups_[g].walls.size());
    if (!fits) return false;
    GroupContactList& l = group_lists_[g];
    l.grain.assign(grain->begin(), grain->end());
    l.member_start.assign(start->begin(), start->end());
    l.member.assign(member->begin(), member->end());
    l.slots.resize(l.grain.size());
    get_slots(*slots, l.slots);
  }
  return true;
}

void Simulation::restore(const CheckpointState& s) {
  if (s.particles.size() != grains.size())
    throw InputError("checkpoint has " + std::to_string(s.particles.size()) +
                     " grains, the scenario " + std::to_string(grains.size()));
  grains = s.particles;  // in the checkpoint's slot order
  index_ids();
  time_ = s.time;
  step_index_ = s.step;
  last_rebuild_time_ = s.last_rebuild_time;
  auto drift = s.extra.find("lists/wall_list_drift");
  wall_list_drift_ = drift != s.extra.end() && drift->second.size() == 1 ? drift->second[0] : 0.0;
  neighbours_.configure(grains.radius, settings_.skin);
  neighbours_.reference_position = s.reference_position;
  neighbours_.row_start = s.row_start;
  neighbours_.partner = s.partner;
  neighbours_.history = s.history;
  neighbours_.assign_slabs();
  move_walls();
  wall_lists_.assign(walls.size(), {});
  bool walls_match = s.walls.size() == walls.size();
  for (std::size_t w = 0; walls_match && w < walls.size(); ++w)
    walls_match = s.walls[w].wall_name == walls[w].name;
  mesh_lists_.assign(walls.size(), {});
  if (walls_match && bodies_ && s.extra.count("bodies/state") == 0)
    walls_match = false;  // a bed checkpoint reused under bodies: the bodies start afresh
  if (walls_match) {
    for (std::size_t w = 0; w < walls.size(); ++w) {
      wall_lists_[w].grain = s.walls[w].grain;
      wall_lists_[w].history = s.walls[w].history;
    }
    if (!restore_bodies_and_meshes(s) || !restore_groups(s))
      throw InputError("checkpoint", "extra", "",
                       "the checkpoint's mesh or wall-group contact lists or body states do not "
                       "fit this scenario's mesh walls, wall groups and bodies");
    move_walls();  // bodies' walls to the restored poses
  } else {
    // A bed reused under other walls: grain-grain history is kept, wall lists start afresh.
    rebuild_wall_and_group_lists();
    rebuild_mesh_lists(grains, walls, settings_.skin, mesh_lists_, settings_.threads);
    wall_list_drift_ = neighbours_.max_displacement(grains);
    last_rebuild_time_ = time_;
    mark_body_poses();
    compute_forces();
  }
}

}  // namespace regolith
