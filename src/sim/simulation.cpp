#include "sim/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "sim/force_passes.hpp"

namespace regolith {

Simulation::Simulation(Particles g, std::vector<Wall> w, std::vector<Material> materials,
                       const ContactSettings& contact,
                       const std::vector<MaterialPairOverride>& overrides,
                       const SimulationSettings& settings)
    : grains(std::move(g)),
      walls(std::move(w)),
      settings_(settings),
      materials_(std::move(materials)),
      pair_table_(resolve_pair_table(materials_, contact, overrides)) {
  settings_.threads =
      std::clamp(settings_.threads, 1, 64);  // 64: per-thread slots in the wall pass
  settings_.models = contact.models;
  neighbours_.configure(grains.radius, settings_.skin);
  force_buffer_.assign(settings_.threads, {});
  torque_buffer_.assign(settings_.threads, {});
  for (int t = 1; t < settings_.threads; ++t) {
    force_buffer_[t].assign(grains.size(), Vec3::Zero());
    torque_buffer_[t].assign(grains.size(), Vec3::Zero());
  }
  diag_.wall_force.assign(walls.size(), Vec3::Zero());
  diag_.wall_torque.assign(walls.size(), Vec3::Zero());
}

void Simulation::initialize() {
  move_walls();
  neighbours_.rebuild(grains, settings_.threads);
  rebuild_wall_lists(grains, walls, settings_.skin, wall_lists_, settings_.threads);
  last_rebuild_time_ = time_;
  compute_forces();
}

// One step, as data flows (leapfrog kick-drift-kick, as pkdgrav; thesis Sec. 1.3):
void Simulation::step() {
  const double dt = settings_.dt;
  {
    ScopedStage s(profile_, Stage::kIntegrate);
    kick(0.5 * dt);  // 1. half kick with the last forces
    drift(dt);       // 2. drift positions
  }
  time_ += dt;
  ++step_index_;
  {
    ScopedStage s(profile_, Stage::kWalls);
    move_walls();  // 3. walls to their prescribed pose at the new time
  }
  {
    ScopedStage s(profile_, Stage::kNeighbour);
    update_lists();  // 4. rebuild the lists only when the skin may have been closed
  }
  compute_forces();  // 5. gravity, grain-grain and grain-wall contacts
  {
    ScopedStage s(profile_, Stage::kIntegrate);
    kick(0.5 * dt);  // 6. second half kick with the new forces
  }
  if (!(diag_.max_overlap_ratio <= settings_.max_overlap_ratio)) {
    std::ostringstream m;
    m << "unstable at t = " << time_ << " s (step " << step_index_ << "): maximum overlap is "
      << diag_.max_overlap_ratio * 100 << "% of a grain radius (bound "
      << settings_.max_overlap_ratio * 100
      << "%). The time step is too large for the stiffness or k_n too small for the speeds.";
    throw InstabilityError(m.str());
  }
}

void Simulation::kick(double h) {
  const std::size_t n = grains.size();
  Vec3* v = grains.velocity.data();
  Vec3* w = grains.spin.data();
  const Vec3* f = grains.force.data();
  const Vec3* t = grains.torque.data();
#pragma omp parallel for num_threads(settings_.threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    v[i] += (h * grains.inv_mass[i]) * f[i];
    w[i] +=
        (h * grains.inv_inertia[i]) * t[i];  // solid sphere: isotropic inertia, no gyroscopic term
  }
}

void Simulation::drift(double dt) {
  const std::size_t n = grains.size();
  Vec3* x = grains.position.data();
  const Vec3* v = grains.velocity.data();
  int finite = 1;
#pragma omp parallel for num_threads(settings_.threads) schedule(static) reduction(min : finite)
  for (std::size_t i = 0; i < n; ++i) {
    x[i] += dt * v[i];
    if (!x[i].allFinite()) finite = 0;
  }
  if (!finite) {
    std::size_t bad = 0;
    while (bad < n && x[bad].allFinite()) ++bad;
    std::ostringstream m;
    m << "unstable at t = " << time_ << " s (step " << step_index_ << "): grain id "
      << grains.id[bad] << " has a non-finite position (NaN or infinity).";
    throw InstabilityError(m.str());
  }
}

void Simulation::move_walls() {
  for (Wall& w : walls) w.move_to(time_);
}

void Simulation::update_lists() {
  double wall_move = 0;
  for (const Wall& w : walls)
    wall_move = std::max(wall_move, w.displacement_bound(last_rebuild_time_, time_));
  if (!neighbours_.needs_rebuild(grains, wall_move)) return;
  neighbours_.rebuild(grains, settings_.threads);
  rebuild_wall_lists(grains, walls, settings_.skin, wall_lists_, settings_.threads);
  last_rebuild_time_ = time_;
}

void Simulation::compute_forces() {
  const std::size_t n = grains.size();
  const int nt = settings_.threads;
  const PassContext ctx{pair_table_.data(), materials_.size(), settings_.dt, nt};
  {
    ScopedStage s(profile_, Stage::kContacts);
    const Vec3 g = settings_.gravity;
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      grains.force[i] = grains.mass[i] * g;
      grains.torque[i].setZero();
    }
    const PassStats ps =
        pair_pass_for(settings_.models)(grains, neighbours_, ctx, force_buffer_, torque_buffer_);
    if (nt > 1) {
#pragma omp parallel for num_threads(nt) schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        for (int t = 1; t < nt; ++t) {  // fixed order: deterministic for a fixed thread count
          grains.force[i] += force_buffer_[t][i];
          grains.torque[i] += torque_buffer_[t][i];
          force_buffer_[t][i].setZero();
          torque_buffer_[t][i].setZero();
        }
      }
    }
    diag_.contacts = ps.contacts;
    diag_.max_overlap_ratio = ps.max_overlap_ratio;
  }
  {
    ScopedStage s(profile_, Stage::kWallContacts);
    const WallPass pass = wall_pass_for(settings_.models);
    diag_.wall_contacts = 0;
    for (std::size_t w = 0; w < walls.size(); ++w) {
      diag_.wall_force[w].setZero();
      diag_.wall_torque[w].setZero();
      const PassStats ws =
          pass(grains, walls[w], wall_lists_[w], ctx, diag_.wall_force[w], diag_.wall_torque[w]);
      diag_.wall_contacts += ws.contacts;
      diag_.max_overlap_ratio = std::max(diag_.max_overlap_ratio, ws.max_overlap_ratio);
    }
  }
}

double Simulation::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < grains.size(); ++i)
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
  s.particles = grains;
  s.skin = settings_.skin;
  s.last_rebuild_time = last_rebuild_time_;
  s.reference_position = neighbours_.reference_position;
  s.row_start = neighbours_.row_start;
  s.partner = neighbours_.partner;
  s.history = neighbours_.history;
  s.walls.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    s.walls[w].wall_name = walls[w].name;
    s.walls[w].grain = wall_lists_[w].grain;
    s.walls[w].history = wall_lists_[w].history;
  }
  return s;
}

void Simulation::restore(const CheckpointState& s) {
  if (s.particles.size() != grains.size())
    throw InputError("checkpoint has " + std::to_string(s.particles.size()) +
                     " grains, the scenario " + std::to_string(grains.size()));
  grains = s.particles;
  time_ = s.time;
  step_index_ = s.step;
  last_rebuild_time_ = s.last_rebuild_time;
  neighbours_.configure(grains.radius, settings_.skin);
  neighbours_.reference_position = s.reference_position;
  neighbours_.row_start = s.row_start;
  neighbours_.partner = s.partner;
  neighbours_.history = s.history;
  move_walls();
  wall_lists_.assign(walls.size(), {});
  bool walls_match = s.walls.size() == walls.size();
  for (std::size_t w = 0; walls_match && w < walls.size(); ++w)
    walls_match = s.walls[w].wall_name == walls[w].name;
  if (walls_match) {
    for (std::size_t w = 0; w < walls.size(); ++w) {
      wall_lists_[w].grain = s.walls[w].grain;
      wall_lists_[w].history = s.walls[w].history;
    }
  } else {
    // A bed reused under other walls: grain-grain history is kept, wall lists start afresh.
    rebuild_wall_lists(grains, walls, settings_.skin, wall_lists_, settings_.threads);
    compute_forces();
  }
}

}  // namespace regolith
