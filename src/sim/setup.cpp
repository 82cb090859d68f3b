#include "sim/setup.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>
#include <sstream>

#include "core/error.hpp"
#include "granular/pair_geometry.hpp"
#include "walls/mesh_contact.hpp"

namespace regolith {

namespace {

std::vector<double> bed_radii(const Scenario& s) {
  std::mt19937_64 rng(s.bed.seed);
  return draw_radii(s.bed.size, s.bed.count, rng);
}

double density_of(const Scenario& s, const GrainSpec& g) {
  return g.density > 0 ? g.density : s.materials[g.material].density;
}

// What a cached settled bed must match to be reused: the scenario's bed inputs (resolved TOML)
// and the derived stiffness and step.
std::string bed_fingerprint(const Scenario& s, const DerivedTimestep& d) {
  std::ostringstream f;
  f.precision(17);
  f << "bed v6 (unloaded, relaxed on the run's spring and gravity) k_n=" << d.k_n << " dt=" << d.dt
    << " skin=" << d.skin << " resort_every=" << s.resort_every << "\n";
  // lattices that tile a periodic box (since v5's beds were saved)
  if (s.box.any() && s.bed.region.lattice != BedRegion::Lattice::kRandom)
    f << "periodic lattice tiles the box\n";
  // lattice sites half a spacing from the region's faces, so no jittered grain pokes out (since
  // the beds of 2026-12-18; random beds are placed as before)
  if (s.bed.region.lattice != BedRegion::Lattice::kRandom) f << "lattice sites clear the faces\n";
  f << s.bed_inputs;
  return f.str();
}

SimulationSettings settings_for(const Scenario& s, const DerivedTimestep& d, int threads) {
  SimulationSettings st;
  st.dt = d.dt;
  st.gravity = s.gravity;
  st.skin = d.skin;
  st.threads = threads;
  st.models = s.contact.models;
  st.max_overlap_ratio = s.max_overlap_ratio;
  st.resort_every = s.resort_every;
  st.adapt_threads = s.adapt_threads;
  st.ballistic_skip = s.ballistic_skip;
  st.ballistic_grain_speed = s.ballistic_grain_speed;
  st.box = s.box;
  st.follow = s.follow;
  st.fresh_bed = s.fresh_bed;
  return st;
}

ContactSettings contact_for(const Scenario& s, const DerivedTimestep& d) {
  ContactSettings c = s.contact;
  c.k_n = d.k_n;
  return c;
}

// m^2, the horizontal area of a bed region (for its height from its grains' volume).
double horizontal_area(const BedRegion& r) {
  if (r.kind == BedRegion::Kind::kCylinder) return kPi * r.radius * r.radius;
  return (r.hi.x() - r.lo.x()) * (r.hi.y() - r.lo.y());
}

// Settling a large bed takes hours (the thesis' 150,000 grains: ~1.5 h on 2 cores). While a bed
// settles for grains.bed.save, its state is saved now and then beside that file, as
// NAME.settling.h5, so that a settling cut short (Ctrl-C, a batch system's kill, a crash, the
// end of a working session) goes on from there when the same scenario is run again. The file's
// scenario text is the bed's fingerprint and then one line saying where the settling stood.
// Where a bed's preparation stands: settling on the softer spring, unloading on it (gravity
// ramped to the run's overlaps), relaxing on the run's spring.
enum class SettlingStage { kSettling, kUnloading, kRelaxing };

const char* stage_name(SettlingStage s) {
  return s == SettlingStage::kSettling    ? "settling"
         : s == SettlingStage::kUnloading ? "unloading"
                                          : "relaxing";
}

struct SettlingMark {
  SettlingStage stage = SettlingStage::kSettling;
  double fall = 0;               // s, free-fall time through the placed column (settling's minimum)
  double settled_time = 0;       // s, simulated settling time (once unloading or relaxing)
  double stage_t0 = 0;           // s, the start time of the unloading or the relaxation
  std::int64_t stage_step0 = 0;  // its first step
  // the unloading's ramp (unload_bed): the fraction of it done at the saved step (its gravity)
  // and the fraction for the steps after it; the step at which its hold at the end ends (-1: not
  // reached)
  double unload_s = 0, unload_s_next = 0;
  std::int64_t hold_end = -1;
  // the relaxation's FIRE state (Fire) after the saved step
  double fire_alpha = 0.1;
  std::int64_t fire_positive = 0;
};

constexpr const char* kSettlingLine = "\n# settling in progress:";

class SettlingFile {
 public:
  SettlingFile(const Scenario& s, std::string fingerprint)
      : fingerprint_(std::move(fingerprint)), interval_(s.output.checkpoint_wall_interval) {
    if (s.bed.save.empty() || !s.grains_checkpoint.empty()) return;  // a bed that is not cached
    const std::filesystem::path save(s.bed.save);
    path_ = save.parent_path() / (save.stem().string() + ".settling.h5");
    last_ = std::chrono::steady_clock::now();
  }
  const std::filesystem::path& path() const { return path_; }

  // The saved state of this bed's settling, or false (none, another bed's, unreadable).
  bool load(CheckpointState& state, SettlingMark& mark) const {
    std::error_code ec;
    if (path_.empty() || !std::filesystem::exists(path_, ec)) return false;
    CheckpointState c;
    try {
      c = read_checkpoint(path_);
    } catch (const InputError& e) {
      std::fprintf(stderr, "note: %s is not used (%s); settling the bed from the start\n",
                   path_.string().c_str(), e.what());
      return false;
    }
    const std::string head = fingerprint_ + kSettlingLine;
    if (c.scenario_toml.compare(0, head.size(), head) != 0) {
      std::fprintf(stderr,
                   "note: %s holds the settling of another bed (the scenario's bed inputs "
                   "changed); settling this one from the start\n",
                   path_.string().c_str());
      return false;
    }
    std::istringstream in(c.scenario_toml.substr(head.size()));
    std::string phase;
    SettlingMark read;  // into the caller's mark only once it has been read whole
    in >> phase >> read.fall >> read.settled_time >> read.stage_t0 >> read.stage_step0 >>
        read.unload_s >> read.unload_s_next >> read.hold_end >> read.fire_alpha >>
        read.fire_positive;
    bool known = false;
    for (SettlingStage st :
         {SettlingStage::kSettling, SettlingStage::kUnloading, SettlingStage::kRelaxing})
      if (phase == stage_name(st)) {
        read.stage = st;
        known = true;
      }
    if (!known) in.setstate(std::ios::failbit);
    if (!in) {
      std::fprintf(stderr,
                   "note: %s is not used (its line of where the settling stood is not this "
                   "version's); settling the bed from the start\n",
                   path_.string().c_str());
      return false;
    }
    mark = read;
    state = std::move(c);
    const char* what[] = {"settling", "unloading", "relaxation"};
    std::fprintf(stderr, "regolith: resuming the bed's %s from %s at t = %g s (step %lld)\n",
                 what[static_cast<int>(mark.stage)], path_.string().c_str(), state.time,
                 static_cast<long long>(state.step));
    return true;
  }

  // Saves `sim` when checkpoint_wall_interval of wall-clock time has gone by since the last save
  // (or the start), or at once with `now`. Written as a checkpoint is: never half a file.
  void save(const Simulation& sim, const SettlingMark& mark, bool now) {
    if (path_.empty()) return;
    const auto t = std::chrono::steady_clock::now();
    if (!now && (interval_ <= 0 || std::chrono::duration<double>(t - last_).count() < interval_))
      return;
    std::ostringstream m;
    m.precision(17);
    m << fingerprint_ << kSettlingLine << ' ' << stage_name(mark.stage) << ' ' << mark.fall << ' '
      << mark.settled_time << ' ' << mark.stage_t0 << ' ' << mark.stage_step0 << ' '
      << mark.unload_s << ' ' << mark.unload_s_next << ' ' << mark.hold_end << ' '
      << mark.fire_alpha << ' ' << mark.fire_positive << "\n";
    std::filesystem::create_directories(std::filesystem::absolute(path_).parent_path());
    write_checkpoint(path_, sim.checkpoint(m.str()));
    last_ = t;
  }

  void remove() const {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove(path_, ec);
  }

 private:
  std::string fingerprint_;
  double interval_;
  std::filesystem::path path_;  // empty: the bed is not saved, nor its settling
  std::chrono::steady_clock::time_point last_;
};

// Runs `step_and_check` (one step and its bookkeeping); on an interrupt saves the settling first,
// so that the same command resumes it, and says where in the Interrupted it throws on.
template <typename F>
void save_on_interrupt(SettlingFile& file, const Simulation& sim, const SettlingMark& mark,
                       F&& step_and_check) {
  try {
    step_and_check();
  } catch (Interrupted& i) {
    file.save(sim, mark, true);
    i.saved = file.path().string();
    throw;
  }
}

// The walls, materials and pair overrides a settled bed is unloaded and relaxed among: the still
// walls without friction. The run starts its grain-wall contacts afresh (build_setup drops the
// wall lists), without their tangential springs: the walls carry the bed by their normal forces
// alone at t = 0. So the walls are frictionless once the bed has settled (a side wall would
// otherwise hold grains up, or down as the bed expands, by a friction the run does not have):
// each wall gets a copy of its material, and each grain material with that copy the pair's
// coefficients with no sliding, rolling or twisting friction.
struct FrictionlessWalls {
  std::vector<Material> materials;
  std::vector<MaterialPairOverride> overrides;
  std::vector<Wall> walls;
};

FrictionlessWalls frictionless_walls(const Scenario& s, const std::vector<Wall>& still) {
  FrictionlessWalls f;
  const std::size_t n_mat = s.materials.size();
  f.materials = s.materials;
  f.materials.insert(f.materials.end(), s.materials.begin(), s.materials.end());
  f.overrides = s.pair_overrides;
  f.walls = still;
  for (Wall& w : f.walls) w.material = static_cast<std::uint16_t>(n_mat + w.material);
  for (std::size_t a = 0; a < n_mat; ++a)
    for (std::size_t b = 0; b < n_mat; ++b) {
      MaterialPairOverride o = pair_material(s.materials, a, b, s.pair_overrides);
      o.b = static_cast<std::uint16_t>(n_mat + b);
      o.mixed.friction_static = o.mixed.friction_rolling = o.mixed.friction_twisting = 0;
      f.overrides.push_back(o);
    }
  return f;
}

// kg: the mass of the grains that move, the most the still walls carry at rest (fixed grains feel
// no walls, and hold up the grains that rest on them).
double moving_mass(const Particles& p) {
  double mass = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.fixed(i)) mass += p.mass[i];
  return mass;
}

// N: the walls' force along `down` at the last pass.
double wall_force_along(const Simulation& sim, const Vec3& down) {
  double f = 0;
  for (const Vec3& w : sim.diagnostics().wall_force) f += w.dot(down);
  return f;
}

// FIRE, the fast inertial relaxation engine (Bitzek, Koskinen, Gaehler, Moseler and Gumbsch
// 2006, Phys. Rev. Lett. 97, 170201), at the run's fixed step: after every step the velocities
// are turned towards the forces, v <- (1 - alpha) v + alpha |v| F^ (|v| and F^ over all grains,
// the spins likewise towards the torques), while the power P = sum F . v + T . w is positive;
// after N_min such steps in a row alpha shrinks by f_alpha; when P turns negative every velocity
// and spin is set to zero and alpha starts again. The paper's N_min = 5, alpha_start = 0.1,
// f_alpha = 0.99 (its step adaptation is left out: the step resolves the contacts). It replaces
// quick-min on each grain (v = (v . F^) F^ if v . F > 0, else 0: Sheppard, Terrell and Henkelman
// 2008, J. Chem. Phys. 128, 134106, Sec. II.B), which stops a grain whenever its own force turns
// against it and so stalls a bed's collective motion; here the test is one for the whole bed.
struct Fire {
  static constexpr int kNMin = 5;
  static constexpr double kAlphaStart = 0.1, kFAlpha = 0.99;
  double alpha = kAlphaStart;
  std::int64_t positive = 0;  // steps with P > 0 in a row

  void apply(Particles& p) {
    double power = 0, vv = 0, ff = 0, ww = 0, tt = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.fixed(i)) continue;
      power += p.force[i].dot(p.velocity[i]) + p.torque[i].dot(p.spin[i]);
      vv += p.velocity[i].squaredNorm();
      ff += p.force[i].squaredNorm();
      ww += p.spin[i].squaredNorm();
      tt += p.torque[i].squaredNorm();
    }
    if (!(power > 0)) {
      for (std::size_t i = 0; i < p.size(); ++i) {
        p.velocity[i].setZero();
        p.spin[i].setZero();
      }
      alpha = kAlphaStart;
      positive = 0;
      return;
    }
    const double cv = ff > 0 ? alpha * std::sqrt(vv / ff) : 0;
    const double cw = tt > 0 ? alpha * std::sqrt(ww / tt) : 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.fixed(i)) continue;
      p.velocity[i] = (1 - alpha) * p.velocity[i] + cv * p.force[i];
      p.spin[i] = (1 - alpha) * p.spin[i] + cw * p.torque[i];
    }
    if (++positive > kNMin) alpha *= kFAlpha;
  }
};

// A settled bed's unloading (unload_bed): gravity from g0 to g1 along a ramp s = 0 -> 1, the
// magnitude geometric in s (each step of s divides it by the same factor, so the overlaps,
// proportional to it, shrink at a constant relative rate) and the direction along the
// normalised chord.
struct Unloading {
  Vec3 g0 = Vec3::Zero(), g1 = Vec3::Zero();
  double duration = 0;  // s of the ramp while the bed keeps up with it
  double hold = 0;      // s at g1 after it
  double damping = 0;   // 1/s, the rate at which every grain's velocity and spin decay
  double time_max = 0;  // s, the bound on the whole unloading
  Vec3 at(double s) const {
    const double m0 = g0.norm(), m1 = g1.norm();
    const Vec3 u = (1 - s) * (g0 / m0) + s * (g1 / m1);
    const double un = u.norm();
    return (un > 0 ? Vec3(u / un) : Vec3(g1 / m1)) * (m0 * std::pow(m1 / m0, s));
  }
};

// How far the walls' force along gravity may exceed the weight under the unloading's gravity
// before its ramp waits for the bed (unload_bed).
constexpr double kUnloadLag = 0.1;

// Unloads a bed settled on k_n x stiffness_factor under the settling gravity g0 before its
// relaxation on the run's spring: on the same soft spring and step, among the frictionless still
// walls, gravity goes from g0 to g1 = the run's gravity x stiffness_factor (u.g1), so that the
// bed follows it from rest to rest. A linear contact's forces, the friction limits included,
// are proportional to k_n at fixed overlaps and spring stretches, so a bed at rest on k_n x
// factor under g1 is at rest on k_n under g1 / factor = the run's gravity: the relaxation that
// follows starts from the run's own overlaps. Without this, a bed settled at 0.1 m/s^2 on
// 0.04 k_n for a run at 2e-5 m/s^2 starts its relaxation with overlaps that carry 200 times its
// run weight (5,000 / 25), and quick-min on the run's spring had not brought the full-scale
// TAGSAM bed to rest in 6 s of simulated time (600,000 steps; its floor still pushing 4.24 N
// against its 0.022 N run weight).
// The ramp runs in u.duration, but waits (at every check, every 1 ms) while the walls push more
// than (1 + kUnloadLag) times the bed's weight under the present gravity: the bed has not
// expanded to it yet. Then it holds g1 for u.hold. Every
// grain's velocity and spin decay at u.damping meanwhile (a drag), which takes out the motion the
// unloading gives the bed; the drag also carries a little of the weight of grains still sinking,
// which is why a deficit of the walls' force does not make the ramp wait. Gravity changes only
// at the checks; the mark keeps the ramp's state there, so that a resumed unloading is the
// uninterrupted one bit for bit.
// Returns the unloading's steps (since its start, also when resumed).
std::int64_t unload_bed(CheckpointState& bed, const FrictionlessWalls& fw,
                        const ContactSettings& soft, SimulationSettings st, const Unloading& u,
                        double ke_target, const SettleProgress& progress, SettlingFile& file,
                        SettlingMark& mark) {
  const bool fresh = mark.stage == SettlingStage::kSettling;
  if (fresh) {
    mark.stage = SettlingStage::kUnloading;
    mark.settled_time = bed.time;
    mark.stage_t0 = bed.time;
    mark.stage_step0 = bed.step;
    mark.unload_s = mark.unload_s_next = 0;
    mark.hold_end = -1;
  }
  const std::int64_t step0 = mark.stage_step0;
  st.gravity = u.at(mark.unload_s);  // the gravity of the state's step (its saved forces)
  Simulation sim(bed.particles, fw.walls, fw.materials, soft, fw.overrides, st);
  sim.restore(bed);
  if (fresh) file.save(sim, mark, true);  // the settled bed, for a resumption
  double s_now = mark.unload_s_next;
  std::int64_t hold_end = mark.hold_end;
  const std::int64_t check_every = std::max<std::int64_t>(1, std::llround(1e-3 / st.dt));
  const double ds = u.duration > 0 ? check_every * st.dt / u.duration : 1.0;
  const std::int64_t max_steps = std::llround(u.time_max / st.dt);
  const double decay = std::exp(-u.damping * st.dt);
  const std::size_t n = sim.grains.size();
  const double mass = moving_mass(sim.grains);
  while (!(hold_end >= 0 && sim.step_index() >= hold_end) && sim.step_index() - step0 < max_steps) {
    sim.set_gravity(u.at(s_now));
    try {
      sim.step();
    } catch (const InstabilityError& e) {
      throw InstabilityError(std::string("while unloading the settled bed: ") + e.what());
    }
    for (std::size_t i = 0; i < n; ++i) {
      sim.grains.velocity[i] *= decay;
      sim.grains.spin[i] *= decay;
    }
    if ((sim.step_index() - step0) % check_every == 0) {
      const Vec3 g = sim.settings().gravity;
      const Vec3 down = g / g.norm();
      const double walls = wall_force_along(sim, down);
      const bool lagging = !fw.walls.empty() && walls > (1 + kUnloadLag) * mass * g.norm();
      double s_next = s_now;
      if (!lagging && s_now < 1) s_next = std::min(1.0, s_now + ds);
      if (s_next >= 1 && hold_end < 0)
        hold_end = sim.step_index() + std::max<std::int64_t>(1, std::llround(u.hold / st.dt));
      mark.unload_s = s_now;
      mark.unload_s_next = s_next;
      mark.hold_end = hold_end;
      save_on_interrupt(file, sim, mark, [&] {
        // the ramp's progress, then the hold's
        const double held = hold_end >= 0 ? u.hold - (hold_end - sim.step_index()) * st.dt : 0.0;
        if (progress)
          progress(SettlePhase::kUnloading, s_now * u.duration + std::max(held, 0.0),
                   u.duration + u.hold, sim.step_index(), sim.kinetic_energy() / n, ke_target);
      });
      file.save(sim, mark, false);
      s_now = s_next;
    }
  }
  if (!(hold_end >= 0 && sim.step_index() >= hold_end)) {
    if (hold_end >= 0)
      std::fprintf(
          stderr,
          "warning: the bed's unloading reached grains.bed.settle.relax_time_max = %g s in "
          "its hold at the end of the gravity ramp: the relaxation starts from there\n",
          u.time_max);
    else
      std::fprintf(stderr,
                   "warning: the bed's unloading reached grains.bed.settle.relax_time_max = %g s "
                   "at %.0f%% of its gravity ramp (the walls pushing more than %g times the "
                   "weight under the ramp's gravity): the relaxation starts from there\n",
                   u.time_max, 100 * s_now, 1 + kUnloadLag);
  }
  bed = sim.checkpoint(bed.scenario_toml);
  return sim.step_index() - step0;
}

// Stress-wave transits across the bed per e-fold of the unloading's gravity ramp (build_setup).
constexpr double kUnloadTransits = 4.0;
// The hold at the end of the unloading, in stress-wave transits.
constexpr double kUnloadHold = 5.0;

// The fraction of the bed's weight by which the walls' force along gravity may exceed it when
// relax_bed stops.
constexpr double kRelaxForceTolerance = 0.02;

// Continues a settled (and unloaded) bed on the run's own spring and step, among the
// frictionless still walls and under the run's gravity (in `settle_settings`), with FIRE after
// every step, until it is at rest: its kinetic energy per grain below `ke_target` and the walls'
// force along gravity no more than kRelaxForceTolerance above the grains' weight (sum m g; not
// tested when there are no walls), or until `time_max` of simulated relaxation. An excess is
// overlaps that would push the bed up at t = 0; a deficit is grains not resting on the bed yet,
// which under the kinetic-energy target have fallen less than ~1e-4 of a radius (KE < 1e-4 m g r
// by default): at 2e-5 m/s^2 the run's overlaps are ~1e-11 m, and a 20,000-grain bed unloaded to
// them ended its relaxation with the walls carrying 56% of its weight at 6e-19 J per grain, 6% of
// its grains apart from all others by a median 7e-14 m (measured, docs/scenarios.md step 4):
// closing those gaps would take the relaxation seconds, and the run does it harmlessly. After the
// unloading the overlaps are the run's already and this takes few steps; it also catches what
// the unloading left (a bed settled on a stiffer spring sinks into the run's overlaps here).
// `mark` says whether `bed` is a settled bed (not relaxing yet) or a relaxation resumed from its
// settling file.
BedRelaxation relax_bed(CheckpointState& bed, const FrictionlessWalls& fw, const DerivedTimestep& d,
                        const ContactSettings& contact, const SimulationSettings& settle_settings,
                        double settling_gravity, double ke_target, double time_max,
                        const SettleProgress& progress, SettlingFile& file, SettlingMark mark) {
  SimulationSettings st = settle_settings;
  st.dt = d.dt;
  Simulation relax(bed.particles, fw.walls, fw.materials, contact, fw.overrides, st);
  relax.restore(bed);
  BedRelaxation r;
  r.ke_target = ke_target;
  const double g = st.gravity.norm();
  const Vec3 down = g > 0 ? Vec3(st.gravity / g) : Vec3::Zero();
  const double mass = moving_mass(relax.grains);  // the one-sided test needs no more of it
  r.weight = mass * g;
  // without gravity the walls must carry nothing: to 2% of the weight under the settling gravity
  const double tolerance = kRelaxForceTolerance * mass * (g > 0 ? g : settling_gravity);
  const std::int64_t check_every = std::max<std::int64_t>(1, std::llround(1e-4 / st.dt));
  if (mark.stage != SettlingStage::kRelaxing) {
    if (mark.stage == SettlingStage::kSettling) mark.settled_time = bed.time;
    mark.stage = SettlingStage::kRelaxing;
    mark.stage_t0 = relax.time();
    mark.stage_step0 = relax.step_index();
  }
  const double t0 = mark.stage_t0;
  const std::int64_t step0 = mark.stage_step0;
  const std::size_t n = relax.grains.size();
  Fire fire;
  fire.alpha = mark.fire_alpha;  // (the defaults for a relaxation that starts now)
  fire.positive = mark.fire_positive;
  if (relax.step_index() == step0) file.save(relax, mark, true);
  auto measure = [&] {
    r.ke_per_grain = relax.kinetic_energy() / n;
    r.wall_force = wall_force_along(relax, down);
    const bool at_rest = r.ke_per_grain < ke_target;
    const bool carried = fw.walls.empty() || r.wall_force - r.weight <= tolerance;
    return at_rest && carried;
  };
  // (measured after steps only: the state restore() leaves has no wall forces yet)
  r.at_rest = false;
  bool first = true;
  while (!r.at_rest && relax.time() - t0 < time_max) {
    try {
      relax.step();
    } catch (const InstabilityError& e) {
      throw InstabilityError(std::string("while relaxing the settled bed on the run's spring: ") +
                             e.what());
    }
    if (first) {  // (of the resumed state, when resumed)
      r.wall_force_start = wall_force_along(relax, down);
      first = false;
    }
    fire.apply(relax.grains);
    if ((relax.step_index() - step0) % check_every == 0) {
      r.at_rest = measure();
      if (r.at_rest) break;  // before the progress call, as in the settling loop
      mark.fire_alpha = fire.alpha;
      mark.fire_positive = fire.positive;
      save_on_interrupt(file, relax, mark, [&] {
        // the relaxation's own time, from 0 (also when it resumes from a settling file)
        if (progress)
          progress(SettlePhase::kRelaxing, relax.time() - t0, time_max, relax.step_index(),
                   r.ke_per_grain, ke_target);
      });
      file.save(relax, mark, false);
    }
  }
  r.steps = relax.step_index() - step0;
  r.time = relax.time() - t0;
  CheckpointState relaxed = relax.checkpoint(bed.scenario_toml);
  relaxed.time = mark.settled_time;  // settling time, for the record
  bed = std::move(relaxed);
  return r;
}

}  // namespace

TimestepInputs timestep_inputs(const Scenario& s) {
  TimestepInputs in;
  in.file = s.path.string();
  in.v_max = s.timestep.v_max;
  in.gravity = s.gravity.norm();
  in.bed_height = s.timestep.bed_height;
  in.bed_area = s.bed.enabled ? horizontal_area(s.bed.region) : 0;
  in.packing_fraction = s.timestep.packing_fraction;
  in.overlap_max = s.timestep.overlap_max;
  in.k_n = s.contact.k_n;
  in.dt = s.timestep.dt;
  in.steps_per_contact = s.timestep.steps_per_contact;
  in.min_steps_per_contact = s.timestep.min_steps_per_contact;
  in.skin = s.timestep.skin;
  in.normal = s.contact.models.normal;
  in.materials = s.materials;
  return in;
}

std::vector<InitialSpeed> initial_speeds(const Scenario& s) {
  std::vector<InitialSpeed> out;
  for (std::size_t k = 0; k < s.grains.size(); ++k) {
    const GrainSpec& g = s.grains[k];
    out.push_back({"grains.list." + std::to_string(k) + ".velocity",
                   g.name.empty() ? "grain " + std::to_string(k) + " of [[grains.list]]"
                                  : "grain '" + g.name + "'",
                   g.velocity.norm()});
  }
  std::size_t fastest = 0;
  for (std::size_t k = 1; k < s.file_grains.size(); ++k)
    if (s.file_grains[k].velocity.norm() > s.file_grains[fastest].velocity.norm()) fastest = k;
  if (!s.file_grains.empty())
    out.push_back({"grains.file",
                   "the fastest grain of " + s.grains_file + " (grain " + std::to_string(fastest) +
                       " of the file)",
                   s.file_grains[fastest].velocity.norm()});
  for (const BodySpec& b : s.bodies) {
    const std::size_t k = std::find(s.body_names.begin(), s.body_names.end(), b.name) -
                          s.body_names.begin();  // its place among [[bodies]]
    out.push_back(
        {"bodies." + std::to_string(k) + ".velocity", "body '" + b.name + "'", b.velocity.norm()});
  }
  return out;
}

std::string speed_warnings(const std::vector<InitialSpeed>& speeds, const DerivedTimestep& d,
                           const TimestepInputs& in) {
  std::ostringstream o;
  o.precision(4);
  if (d.typical_mass == 0) return "";  // no grains: k_n holds no grain impact
  for (const InitialSpeed& v : speeds) {
    // (a relative margin: k_n of Eq. 1.13 gives back v_max only to rounding)
    if (!(v.speed > d.design_speed * (1 + 1e-9))) continue;
    o << "warning: " << in.file << ": key '" << v.key << "': " << v.what << " starts at " << v.speed
      << " m/s, faster than the " << d.design_speed << " m/s for which k_n = " << d.k_n << " N/m "
      << (d.k_n_given ? "(given)" : "(derived)")
      << " keeps an impact's overlap within timestep.overlap_max = " << in.overlap_max
      << " of the smallest radius (Eq. 1.13): its impacts will overlap more; ";
    if (d.k_n_given)  // Eq. 1.13: k_n grows with v^2
      o << "raise contact.k_n to "
        << d.k_n * (v.speed / d.design_speed) * (v.speed / d.design_speed)
        << " N/m or more, or set it to \"auto\" with timestep.v_max = " << v.speed << "\n";
    else
      o << "raise timestep.v_max to " << v.speed << " m/s or more\n";
  }
  return o.str();
}

Particles grain_masses(const Scenario& s) {
  Particles p;
  if (!s.grains_checkpoint.empty()) p = read_checkpoint(s.grains_checkpoint).particles;
  if (s.bed.enabled) {
    const double rho = s.materials[s.bed.material].density;
    std::int64_t id = static_cast<std::int64_t>(p.size());
    for (double r : bed_radii(s))
      p.add(id++, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), r, rho, s.bed.material);
  }
  for (const auto* list : {&s.file_grains, &s.grains})
    for (const GrainSpec& g : *list)
      p.add(static_cast<std::int64_t>(p.size()), g.position, g.velocity, g.spin, g.radius,
            density_of(s, g), g.material);
  return p;
}

void check_periodic_box(const Scenario& s, const std::vector<double>& radius, double skin) {
  double r_max = 0;
  for (double r : radius) r_max = std::max(r_max, r);
  const double range = 2 * r_max + skin;  // the farthest two grains' centres may interact
  for (int a = 0; a < 3; ++a) {
    if (!s.box.periodic[a]) continue;
    const double L = s.box.length(a);
    if (L >= 2 * range) continue;
    std::ostringstream m;
    m << "the box is " << L << " m long along "
      << "xyz"[a] << ", less than twice the interaction range (2 x (2 r_max + skin) = 2 x (2 x "
      << r_max << " + " << skin << ") = " << 2 * range
      << " m): a grain would meet two images of another; make the box longer";
    std::ostringstream v;
    v << "[" << s.box.lo[a] << ", " << s.box.hi[a] << "]";
    throw InputError(s.path.string(), std::string("periodic.") + "xyz"[a], v.str(), m.str());
  }
}

void check_initial_overlaps(const std::string& file, double max_initial_overlap, const Particles& p,
                            const std::vector<Wall>& walls, std::size_t first_checked,
                            const PeriodicBox& box) {
  NeighbourList nl;
  nl.configure(p.radius, 0.0);
  nl.set_box(box);
  nl.rebuild(p, 1);
  const double bound = max_initial_overlap;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const std::size_t j = nl.partner[k];
      if (i < first_checked && j < first_checked) continue;
      const double overlap =
          p.radius[i] + p.radius[j] - nl.space().displacement(p.position[i], p.position[j]).norm();
      if (overlap > bound * std::min(p.radius[i], p.radius[j])) {
        std::ostringstream m;
        m << "grains " << p.id[i] << " and " << p.id[j] << " overlap by " << overlap << " m ("
          << 100 * overlap / std::min(p.radius[i], p.radius[j])
          << "% of the smaller radius) at the start; the bound is simulation.max_initial_overlap = "
          << bound;
        throw InputError(file, "grains", "", m.str());
      }
    }
  std::vector<std::uint32_t> cand;
  for (Wall w : walls) {
    w.move_to(0.0);  // the pose at t = 0 (a body's wall: where it was given)
    // a settled bed never saw the walls of bodies: check those against every grain
    for (std::size_t i = w.body >= 0 ? 0 : first_checked; i < p.size(); ++i) {
      double overlap = 0;
      if (w.shape == WallShape::kMesh) {  // through the cell grid: a mesh may be large
        const Vec3 local = w.frame.transpose() * (p.position[i] - w.origin);
        cand.clear();
        mesh_candidates(*w.mesh, local, p.radius[i], cand);
        MeshContactPoint mc[kMaxMeshContacts];
        const int n = mesh_contacts(*w.mesh, local, p.radius[i], cand.data(), cand.size(), mc);
        for (int k = 0; k < n; ++k) overlap = std::max(overlap, p.radius[i] - mc[k].distance);
        if (w.mesh->grain_side != 0 && mesh_contains(*w.mesh, local) != (w.mesh->grain_side < 0)) {
          std::ostringstream m;
          m << "grain " << p.id[i] << " lies " << (w.mesh->grain_side > 0 ? "inside" : "outside")
            << " the closed mesh of wall '" << w.name << "' at the start (side = \""
            << (w.mesh->grain_side > 0 ? "outer" : "inner") << "\"); move the mesh or the grains";
          throw InputError(file, "grains", "", m.str());
        }
      } else {
        overlap = p.radius[i] - w.closest(p.position[i]).distance;
      }
      if (overlap > bound * p.radius[i]) {
        std::ostringstream m;
        m << "grain " << p.id[i] << " overlaps wall '" << w.name << "' by " << overlap
          << " m at the start; the bound is simulation.max_initial_overlap = " << bound;
        throw InputError(file, "grains", "", m.str());
      }
    }
  }
}

namespace {

// Bullet's collision shapes of the dynamic bodies, when simulation.body_collisions asks for them:
// outer shells as spheres, meshes as their convex hulls. Bullet multiplies the two bodies'
// restitution and friction, so each body gets the square root of its first wall's material
// values: two bodies of one material collide with that material's coefficients.
std::vector<BodyCollision> body_collisions(const Scenario& s) {
  std::vector<BodyCollision> c;
  if (!s.body_collisions) return c;
  c.resize(s.bodies.size());
  for (const Wall& w : s.walls) {
    if (w.body < 0) continue;
    BodyCollision& b = c[w.body];
    if (b.parts.empty()) {
      b.restitution = std::sqrt(s.materials[w.material].restitution_normal);
      b.friction = std::sqrt(s.materials[w.material].friction_static);
    }
    CollisionPart part;
    if (w.shape == WallShape::kSphereShell) {
      part.centre = w.origin0;
      part.radius = w.shell_radius;
    } else {  // a mesh (load_scenario refuses other shapes)
      part.sphere = false;
      for (const Vec3& v : w.mesh->mesh.vertices) part.points.push_back(w.origin0 + w.frame0 * v);
    }
    b.parts.push_back(std::move(part));
  }
  return c;
}

}  // namespace

void check_sensor_rates(const Scenario& s, double dt) {
  for (std::size_t k = 0; k < s.sensors.size(); ++k)
    if (s.sensors[k].rate * dt > 1 + 1e-9) {
      std::ostringstream v, m;
      v << s.sensors[k].rate;
      m << "sensor '" << s.sensors[k].name << "' samples faster than the step: the rate must be "
        << "<= 1/dt = " << 1 / dt << " Hz (dt = " << dt << " s)";
      throw InputError(s.path.string(), "sensors." + std::to_string(k) + ".rate", v.str(), m.str());
    }
}

namespace {

// [[bodies]] clearance: each such body moved along z, its walls with it, so that its lowest
// point lies that far above the bed surface under it (bed_surface_under, within its walls'
// horizontal reach); the bed has settled by now.
void place_above_bed(Scenario& s, const Particles& grains, std::size_t bed_grains) {
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    const double clearance = b < s.body_clearance.size() ? s.body_clearance[b] : std::nan("");
    if (std::isnan(clearance)) continue;
    BodySpec& body = s.bodies[b];
    for (const JointSpec& j : s.joints)
      if (j.body_a == int(b) || j.body_b == int(b))
        throw InputError(s.path.string(), "bodies", body.name,
                         "clearance is for a free body; place a body with joints by its "
                         "position (its joints' anchors are given in the scenario)");
    double low = std::numeric_limits<double>::infinity(), reach = 0;
    for (const Wall& wall : s.walls) {
      if (wall.body != int(b)) continue;
      Wall at_start = wall;  // in its pose at t = 0
      at_start.origin = wall.origin0;
      at_start.frame = wall.frame0;
      low = std::min(low, at_start.lowest_z());
      reach = std::max(reach, (wall.origin0 - body.com).norm() + wall.extent());
    }
    double highest = 0;
    double surface = bed_surface_under(grains, bed_grains, body.com, reach, s.box, -1, &highest);
    if (std::isnan(surface))
      throw InputError(s.path.string(), "bodies", body.name,
                       "clearance needs bed grains under the body to find the surface; none lie "
                       "within its reach (" +
                           std::to_string(reach) + " m)");
    // a grain standing more than the clearance above that surface (a boulder settled with the
    // bed): the clearance is taken above its top, so that the body does not start inside it
    const bool boulder = highest > surface + clearance;
    if (boulder) surface = highest;
    const double dz = surface + clearance - low;
    body.com.z() += dz;
    for (Wall& wall : s.walls)
      if (wall.body == int(b)) wall.origin0.z() += dz;
    std::fprintf(
        stderr,
        "regolith: body '%s' placed with its lowest point %g m above the %s (z = %g m): "
        "moved by %+g m, centre of mass at z = %g m\n",
        body.name.c_str(), clearance,
        boulder ? "highest grain under it, which stands above the bed surface" : "bed surface",
        surface, dz, body.com.z());
  }
}

}  // namespace

double bed_surface_under(const Particles& grains, std::size_t bed_grains, const Vec3& x,
                         double column, const PeriodicBox& box, std::int64_t exclude,
                         double* highest) {
  std::vector<double> tops;
  const PairSpace space(box);
  for (std::size_t i = 0; i < grains.size(); ++i) {
    if (grains.id[i] < 0 || grains.id[i] >= std::int64_t(bed_grains) || grains.id[i] == exclude)
      continue;
    const Vec3 d = space.displacement(x, grains.position[i]);
    if (std::hypot(d.x(), d.y()) < column)
      tops.push_back(grains.position[i].z() + grains.radius[i]);
  }
  if (tops.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(tops.begin(), tops.end(), std::greater<double>());
  if (highest) *highest = tops.front();
  const std::size_t n = std::min<std::size_t>(10, tops.size());
  double surface = 0;
  for (std::size_t i = 0; i < n; ++i) surface += tops[i] / double(n);
  return surface;
}

Setup build_setup(Scenario& s, int threads, const SettleProgress& progress) {
  Setup out;
  {
    // every grain's radius and mass (checkpoint, bed, file, list), freed at the end of this scope
    const Particles masses = grain_masses(s);
    out.timestep = derive_timestep(timestep_inputs(s), masses);
    check_periodic_box(s, masses.radius, out.timestep.skin);  // before a bed settles
  }
  const DerivedTimestep& d = out.timestep;
  check_sensor_rates(s, d.dt);

  Particles grains;
  CheckpointState start;
  bool have_start = false;
  if (!s.grains_checkpoint.empty()) {
    start = read_checkpoint(s.grains_checkpoint);
    grains = start.particles;
    have_start = true;
    for (std::uint16_t m : grains.material)
      if (m >= s.materials.size())
        throw InputError(s.path.string(), "grains.checkpoint", s.grains_checkpoint,
                         "the checkpoint's grains use material #" + std::to_string(m) +
                             " but the scenario defines only " +
                             std::to_string(s.materials.size()) +
                             " (materials are numbered in alphabetical order of their names)");
  }

  // the ids of the listed grains the bed settles around: after the checkpoint's grains
  std::int64_t next_with_bed = static_cast<std::int64_t>(grains.size());
  if (s.bed.enabled) {
    const std::string fingerprint = bed_fingerprint(s, d);
    bool cached = false;
    std::error_code ec;
    if (!s.bed.save.empty() && std::filesystem::exists(s.bed.save, ec)) {
      CheckpointState c;
      try {
        c = read_checkpoint(s.bed.save);
      } catch (const InputError& e) {  // a cache of an older format or a damaged one: settle anew
        std::fprintf(stderr, "note: the saved bed is not used (%s); settling it again\n", e.what());
      }
      if (!c.scenario_toml.empty() && c.scenario_toml == fingerprint && !have_start) {
        start = std::move(c);
        grains = start.particles;
        have_start = true;
        cached = true;
        out.bed_from_cache = true;
      }
    }
    if (!cached) {
      SettlingFile file(s, fingerprint);
      CheckpointState resumed;
      SettlingMark mark;
      const bool resume = file.load(resumed, mark);
      Particles bed = resume ? resumed.particles : grains;
      if (!resume) {
        // a checkpoint's grains below grains.fixed_below are the substrate the bed settles on
        // (the glued floor of the angle-of-repose runs): fixed already while it settles
        if (s.fixed_below)
          for (std::size_t i = 0; i < bed.size(); ++i)
            if (bed.position[i].z() < *s.fixed_below) bed.fix(i);
        // listed grains with_bed first, so the bed fills around them (an intruder at the bottom)
        std::vector<PlacedGrain> around;
        const std::size_t first_with_bed = bed.size();
        for (const GrainSpec& g : s.grains) {
          if (!g.with_bed) continue;
          bed.add(static_cast<std::int64_t>(bed.size()), g.position, g.velocity, g.spin, g.radius,
                  density_of(s, g), g.material);
          s.box.wrap(bed.position.back(), bed.image.back());
          if (g.fixed) bed.fix(bed.size() - 1);
          around.push_back({bed.position.back(), g.radius});
        }
        // those grains against each other, the checkpoint's grains and the walls, as listed
        // grains are checked after settling
        if (!around.empty())
          check_initial_overlaps(s.path.string(), s.max_initial_overlap, bed, s.walls,
                                 first_with_bed, s.box);
        std::mt19937_64 rng(s.bed.seed);
        const std::vector<double> radii = draw_radii(s.bed.size, s.bed.count, rng);
        place_grains(radii, s.bed.region, s.bed.gap, s.materials[s.bed.material].density,
                     s.bed.material, static_cast<std::int64_t>(bed.size()), rng, bed,
                     s.path.string(), "grains.bed.region", around, s.box);
        sort_spatially(bed, d.skin);  // placed in lattice order: settle in memory order
        // settle for at least the free-fall time through the filled column before testing the
        // energy
        double z_lo = 1e300, z_hi = -1e300;
        for (const Vec3& x : bed.position) {
          z_lo = std::min(z_lo, x.z());
          z_hi = std::max(z_hi, x.z());
        }
        const Vec3 g0 = s.bed.settle_gravity ? *s.bed.settle_gravity : s.gravity;
        mark.fall = std::sqrt(2.0 * std::max(z_hi - z_lo, 0.0) / std::max(g0.norm(), 1e-12));
      }
      SimulationSettings st = settings_for(s, d, threads);
      if (s.bed.settle_gravity) st.gravity = *s.bed.settle_gravity;
      ContactSettings soft = contact_for(s, d);
      soft.k_n *= s.bed.settle_stiffness_factor;
      st.dt /= std::sqrt(s.bed.settle_stiffness_factor);
      // the walls stand still while the bed settles (a shaking floor starts shaking afterwards)
      // The walls of dynamic bodies are not there yet: bodies arrive after settling, as
      // [[grains.list]] grains do.
      std::vector<Wall> still;
      for (const Wall& w : s.walls)
        if (w.body < 0) still.push_back(w);
      for (Wall& w : still) {  // frozen in their pose at t = 0
        w.move_to(0.0);
        w.origin0 = w.origin;
        w.frame0 = w.frame;
        w.motion.kind = MotionKind::kFixed;
      }
      // the mean mass and radius of the grains that move (a fixed boulder is not one of them),
      // summed in the order of their ids: a resumed bed's grains are in another memory order
      // (re-sorted while settling), and these means set the unloading's every step
      double mean_mass = 0, mean_r = 0;
      {
        std::vector<std::pair<std::int64_t, std::size_t>> by_id;
        for (std::size_t i = 0; i < bed.size(); ++i)
          if (!bed.fixed(i)) by_id.emplace_back(bed.id[i], i);
        std::sort(by_id.begin(), by_id.end());
        for (const auto& [id, i] : by_id) {
          mean_mass += bed.mass[i] / by_id.size();
          mean_r += bed.radius[i] / by_id.size();
        }
      }
      const double g = std::max(st.gravity.norm(), 1e-12);
      const double threshold =
          s.bed.settle_ke_per_grain > 0 ? s.bed.settle_ke_per_grain : 1e-4 * mean_mass * g * mean_r;
      if (mark.stage == SettlingStage::kSettling) {
        Simulation settle(bed, still, s.materials, soft, s.pair_overrides, st);
        if (resume)
          settle.restore(resumed);
        else
          settle.initialize();
        const std::int64_t check_every =
            std::max<std::int64_t>(1, static_cast<std::int64_t>(1e-3 / st.dt));
        double ke = settle.kinetic_energy() / bed.size();
        while (settle.time() < s.bed.settle_time_max) {
          try {
            settle.step();
          } catch (const InstabilityError& e) {
            throw InstabilityError(std::string("while settling the bed: ") + e.what() +
                                   " Try grains.bed.settle.stiffness_factor > 1 (a stiffer "
                                   "spring).");
          }
          if (settle.step_index() % check_every == 0) {
            ke = settle.kinetic_energy() / bed.size();
            // the stop test first: an interrupt then saves only a state the loop goes on from,
            // so that a resumed settling stops where an uninterrupted one does
            if (settle.time() > std::min(mark.fall, 0.5 * s.bed.settle_time_max) && ke < threshold)
              break;
            save_on_interrupt(file, settle, mark, [&] {
              if (progress)
                progress(SettlePhase::kSettling, settle.time(), s.bed.settle_time_max,
                         settle.step_index(), ke, threshold);
            });
            file.save(settle, mark, false);
          }
        }
        if (!(ke < threshold))
          std::fprintf(
              stderr,
              "warning: the bed reached grains.bed.settle.time_max = %g s with %g J of kinetic "
              "energy per grain, above the target %g J: it is not fully at rest\n",
              s.bed.settle_time_max, ke, threshold);
        start = settle.checkpoint(fingerprint);
      } else {
        start = std::move(resumed);
        start.scenario_toml = fingerprint;
      }
      const FrictionlessWalls fw = frictionless_walls(s, still);
      SimulationSettings run_gravity = st;
      run_gravity.gravity = s.gravity;
      const double g_run = s.gravity.norm();
      // The target energy scales with the run's gravity (the settling one for a run without
      // gravity).
      const double relax_threshold = s.bed.settle_ke_per_grain > 0 || g_run == 0
                                         ? threshold
                                         : 1e-4 * mean_mass * g_run * mean_r;
      // Unloaded on the settling spring (unload_bed) when its overlaps are not the run's: to the
      // gravity g_run x factor at which they are (a run without gravity: to 1e-4 of the settling
      // one, the relaxation then without any).
      Unloading u;
      u.g0 = st.gravity;
      u.g1 = g_run > 0 ? Vec3(s.gravity * s.bed.settle_stiffness_factor) : Vec3(1e-4 * st.gravity);
      const double m0 = u.g0.norm(), m1 = u.g1.norm();
      // (a bed whose overlaps are smaller than the run's, settled on a stiffer spring or in a
      // lower gravity, sinks into them as it relaxes: not unloaded)
      const bool unload = m0 > 0 && m1 < m0 / 1.05;
      if (unload && mark.stage != SettlingStage::kRelaxing) {
        // A stress wave crosses the bed in about t_w = (H / d) sqrt(m / k): H / d grain layers
        // (H the bed height from its volume, d the mean diameter), each passed in about
        // sqrt(m / k), a mean grain on the soft spring (a chain's sound speed d sqrt(k / m),
        // e.g. Kittel, Introduction to Solid State Physics, Ch. 4). The ramp gives each e-fold
        // of gravity kUnloadTransits such times (it waits where the bed is slower), the drag's
        // rate is 1 / t_w (near critical for the bed's slowest mode, measured ~3x slower than
        // the chain's pi / (2 t_w) on a 20,000-grain bed), and the hold is kUnloadHold t_w.
        const double k_soft = soft.k_n;
        const double layers = d.bed_height > 0 ? d.bed_height / (2 * mean_r) : 1.0;
        const double t_w = layers * std::sqrt(mean_mass / k_soft);
        u.duration =
            s.bed.unload_time > 0 ? s.bed.unload_time : kUnloadTransits * std::log(m0 / m1) * t_w;
        u.damping = 1 / t_w;
        u.hold = kUnloadHold * t_w;
        u.time_max = s.bed.relax_time_bound();
        const std::int64_t steps =
            unload_bed(start, fw, soft, st, u, relax_threshold, progress, file, mark);
        out.unload_time = static_cast<double>(steps) * st.dt;
        std::fprintf(stderr,
                     "regolith: bed unloaded on the settling spring (k_n = %g N/m, dt = %g s) from "
                     "%g to %g m/s^2 in %lld steps (%g s; ramp %g s, hold %g s, drag %g 1/s)\n",
                     k_soft, st.dt, m0, m1, static_cast<long long>(steps), out.unload_time,
                     u.duration, u.hold, u.damping);
      }
      out.relaxation = relax_bed(start, fw, d, contact_for(s, d), run_gravity, g, relax_threshold,
                                 s.bed.relax_time_bound(), progress, file, mark);
      const BedRelaxation& r = out.relaxation;
      std::fprintf(stderr,
                   "regolith: bed relaxed on the run's spring (k_n = %g N/m, dt = %g s) for %lld "
                   "steps (%g s): KE/grain %g J (target %g), walls' force along gravity %g N "
                   "against the grains' weight %g N\n",
                   d.k_n, d.dt, static_cast<long long>(r.steps), r.time, r.ke_per_grain,
                   r.ke_target, r.wall_force, r.weight);
      if (!r.at_rest)
        std::fprintf(stderr,
                     "warning: the bed did not come back to rest on the run's spring within "
                     "grains.bed.settle.relax_time_max = %g s of relaxation: it starts the run "
                     "with %g J of kinetic energy per grain (target %g) and the walls carrying "
                     "%g N of its %g N weight\n",
                     s.bed.relax_time_bound(), r.ke_per_grain, r.ke_target, r.wall_force, r.weight);
      start.pairs.reference_position = start.particles.position;
      start.walls.clear();  // their slots are stale; the run rebuilds the wall lists
      start.meshes.clear();
      start.groups.clear();
      grains = start.particles;
      have_start = true;
      for (auto& v : grains.velocity) v.setZero();
      for (auto& w : grains.spin) w.setZero();
      for (auto& im : grains.image) im.setZero();  // the run counts its own periods
      start.particles = grains;
      // (a bed filled over a checkpoint's grains holds them too, which its key does not say:
      // not cached)
      if (!s.bed.save.empty() && s.grains_checkpoint.empty()) {
        std::filesystem::create_directories(std::filesystem::absolute(s.bed.save).parent_path());
        write_checkpoint(s.bed.save, start);
      }
      file.remove();  // the bed is saved: its settling is over
    }
    // settled grains come to rest exactly; the run starts from there, counting its own periods
    for (auto& v : grains.velocity) v.setZero();
    for (auto& w : grains.spin) w.setZero();
    for (auto& im : grains.image) im.setZero();
  }
  // Checkpoint and settled bed grains are not checked against each other; file and listed
  // grains are checked against everything.
  const std::size_t unchecked = grains.size();
  for (const GrainSpec& g : s.file_grains)
    grains.add(static_cast<std::int64_t>(grains.size()), g.position, g.velocity, g.spin, g.radius,
               g.density, g.material);
  out.file_grains = s.file_grains.size();
  std::vector<GrainSpec>().swap(s.file_grains);  // the grains are the simulation's from here
  out.bed_grains = grains.size();

  for (const GrainSpec& g : s.grains) {
    if (g.with_bed) {  // settled with the bed: one of its grains now
      out.named_grain.push_back(next_with_bed++);
      continue;
    }
    out.named_grain.push_back(std::int64_t(grains.size()));
    grains.add(static_cast<std::int64_t>(grains.size()), g.position, g.velocity, g.spin, g.radius,
               density_of(s, g), g.material);
    if (g.fixed) grains.fix(grains.size() - 1);
  }
  if (s.fixed_below)
    for (std::size_t i = 0; i < grains.size(); ++i)
      if (grains.position[i].z() < *s.fixed_below) grains.fix(i);
  grains.wrap_into(s.box);
  place_above_bed(s, grains, out.bed_grains);
  check_initial_overlaps(s.path.string(), s.max_initial_overlap, grains, s.walls, unchecked, s.box);
  // every grain in the memory order of the neighbour list (bed, file and listed grains alike;
  // grains mix while settling), the bed's springs with them
  if (have_start) {
    const std::uint32_t end = start.pairs.row_start.empty() ? 0 : start.pairs.row_start.back();
    start.pairs.row_start.resize(grains.size() + 1, end);
  }
  sort_spatially(grains, d.skin, start.pairs.row_start, start.pairs.partner, start.pairs.history);

  // the grains move into the simulation (a bed's start keeps its own copy for the springs)
  if (have_start) start.particles = grains;
  out.sim = std::make_unique<Simulation>(std::move(grains), s.walls, s.materials, contact_for(s, d),
                                         s.pair_overrides, settings_for(s, d, threads));
  if (!s.bodies.empty()) {
    auto bodies = std::make_unique<RigidBodies>(s.bodies, s.joints, body_collisions(s));
    bodies->set_thrusters(s.thrusters);
    out.sim->attach_bodies(std::move(bodies));
  }
  if (have_start) {
    // keep the bed's grain-grain springs (its rows, extended and sorted with the grains above)
    CheckpointState carry = std::move(start);
    carry.time = 0;
    carry.step = 0;
    carry.last_rebuild_time = 0;
    carry.walls.clear();
    carry.pairs.reference_position = carry.particles.position;
    // a bed settled (or cached) under other sub-models keeps the springs this run's use
    carry.pairs.history.relayout(out.sim->history_layout());
    out.sim->restore(carry);
    out.sim->initialize();
  } else {
    out.sim->initialize();
  }
  if (s.fresh_bed) out.sim->keep_fresh_bed();  // the bed at the start (a restart's too)
  if (!s.sensors.empty()) out.sim->attach_sensors(s.sensors);
  return out;
}

}  // namespace regolith
