// `regolith run` and `regolith validate`.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/run_output.hpp"
#include "io/run_summary.hpp"
#include "io/scenario_reader.hpp"
#include "io/toml_writer.hpp"
#include "sim/bounce.hpp"
#include "sim/recorders.hpp"
#include "sim/scenario_fingerprint.hpp"
#include "sim/setup.hpp"
#include "sim/touchdown.hpp"
#include "walls/mesh_contact.hpp"
#include "walls/wall_surface.hpp"

namespace regolith {

namespace {

PenetrationProbe make_probe(const ProbeSpec& spec, const Scenario& s, const Setup& setup) {
  const Simulation& sim = *setup.sim;
  const Particles& p = sim.grains;
  PenetrationProbe probe;
  Vec3 x;
  double column;
  if (!spec.body.empty()) {
    probe.name = spec.body;
    for (std::size_t b = 0; b < s.bodies.size(); ++b)
      if (s.bodies[b].name == spec.body) probe.body = int(b);
    x = sim.bodies()->com(probe.body);
    column = 0;
    for (const Wall& w : sim.walls)  // the body's horizontal reach, bounded
      if (w.body == probe.body) column = std::max(column, (w.origin - x).norm() + w.extent());
  } else {
    std::size_t k = 0;
    while (s.grains[k].name != spec.grain) ++k;
    probe.name = spec.grain;
    probe.grain = setup.named_grain[k];
    const std::size_t i = sim.slot_of(probe.grain);
    x = p.position[i];
    column = p.radius[i];
  }
  if (spec.surface_given) {  // the surface as given: nothing to measure (a run without a bed)
    probe.surface_z = spec.surface_z;
    return probe;
  }
  if (spec.column_radius > 0) column = spec.column_radius;
  probe.surface_z =
      bed_surface_under(p, setup.bed_grains, x, column, sim.settings().box, probe.grain);
  if (std::isnan(probe.surface_z))
    throw InputError(s.path.string(), "probes", probe.name,
                     "no bed grain lies under the probe's grain or body: cannot find the bed "
                     "surface (give the probe's surface_z, m)");
  return probe;
}

// m: the largest radius of the bed's grains (ids below setup.bed_grains)
double max_bed_radius(const Setup& setup) {
  const Particles& p = setup.sim->grains;
  double r = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] >= 0 && p.id[i] < std::int64_t(setup.bed_grains)) r = std::max(r, p.radius[i]);
  return r;
}

// A touchdown probe: the head's penetration probe (its bed surface), the bodies and the joint.
TouchdownProbe make_touchdown(const ProbeSpec& spec, const Scenario& s, const Setup& setup) {
  ProbeSpec head;
  head.type = "penetration";
  head.body = spec.head;
  head.column_radius = spec.column_radius;
  int spacecraft = -1, joint = -1;
  for (std::size_t b = 0; b < s.bodies.size(); ++b)
    if (s.bodies[b].name == spec.spacecraft) spacecraft = int(b);
  for (std::size_t j = 0; j < s.joints.size(); ++j)
    if (s.joints[j].name == spec.joint) joint = int(j);
  const double max_radius = max_bed_radius(setup);
  return TouchdownProbe(spec.name, make_probe(head, s, setup), spacecraft, joint, spec.speed_time,
                        std::int64_t(setup.bed_grains), max_radius, setup.sim->settings().dt);
}

// A bounce probe: the body, and the bed surface under it for the ejecta (none without bed
// grains).
BounceProbe make_bounce(const ProbeSpec& spec, const Scenario& s, const Setup& setup) {
  int body = -1;
  for (std::size_t b = 0; b < s.bodies.size(); ++b)
    if (s.bodies[b].name == spec.body) body = int(b);
  const double max_radius = max_bed_radius(setup);
  double surface = 0;
  if (setup.bed_grains > 0) {
    ProbeSpec under;
    under.type = "penetration";
    under.body = spec.body;
    under.column_radius = spec.column_radius;
    surface = make_probe(under, s, setup).surface_z;
  }
  return BounceProbe(spec.name, body, spec.quiet_time, std::int64_t(setup.bed_grains), surface,
                     max_radius, spec.normal);
}

// A bounce probe's phases as a table, one line each (the quantities of bounce_summary).
void print_bounces(std::ostream& out, const std::string& name, const std::vector<Bounce>& bs) {
  out << "bounce '" << name << "': " << bs.size() << " contact phase(s)\n";
  char line[320];
  std::snprintf(line, sizeof line, "  %2s %10s %9s %10s %10s %7s %7s %7s %10s %11s %11s %8s\n", "#",
                "touch [s]", "dur [s]", "|v_in| m/s", "|v_out|", "eCOR_v", "eCOR_n", "eCOR_E",
                "pen. [m]", "work [J]", "grains [J]", "ejecta");
  out << line;
  for (std::size_t i = 0; i < bs.size(); ++i) {
    const Bounce& b = bs[i];
    std::snprintf(
        line, sizeof line,
        "  %2zu %10.4g %9.3g %10.4g %10.4g %7.4f %7.4f %7.4f %10.3g %11.4g %11.4g %8.0f\n", i + 1,
        b.touch_time, b.duration(), b.velocity_in.norm(), b.velocity_out.norm(), b.speed_ratio(),
        b.normal_ratio, b.energy_ratio(), b.penetration, b.work_on_ground, b.grain_energy_gain(),
        b.ejecta_count);
    out << line;
  }
}

// A probe's summary in words, one quantity a line: "touchdown 'tag': peak ground force = 81 N
// at ..." (the quantity's name in words, its value and unit, its meaning).
void print_summary(std::ostream& out, const SummaryGroup& g) {
  for (const SummaryValue& v : g.values) {
    std::string words = v.name;
    std::replace(words.begin(), words.end(), '_', ' ');
    out << g.kind << " '" << g.name << "': " << words << " = ";
    if (std::isnan(v.value))
      out << "not reached";
    else
      out << v.value << (v.unit == "1" ? "" : " " + v.unit);
    out << " (" << v.description << ")\n";
  }
}

// Every wall as triangles, in its frame (walls/wall_surface.hpp), for the run file's pictures.
// A plane becomes a square centred under the grains and the finite walls at the start, as wide
// as the diagonal of their bounding box.
std::vector<WallSurface> wall_surfaces(const Simulation& sim) {
  std::vector<WallSurface> out;
  Eigen::AlignedBox<double, 3> box;
  for (const Vec3& x : sim.grains.position) box.extend(x);
  for (const Wall& w : sim.walls) {
    out.push_back(wall_surface(w, 0.0, w.origin));
    if (w.shape != WallShape::kPlane)
      for (const Vec3& v : out.back().mesh.vertices) box.extend(Vec3(w.origin + w.frame * v));
  }
  const bool empty = box.isEmpty();
  const Vec3 centre = empty ? Vec3::Zero() : Vec3(box.center());
  const double half = empty ? 0.5 : std::max(box.diagonal().norm() / 2, 1e-3);
  for (std::size_t k = 0; k < sim.walls.size(); ++k) {
    const Wall& w = sim.walls[k];
    if (w.shape != WallShape::kPlane) continue;
    // the square's centre, as a point at t = 0 for wall_surface: the plane may have moved
    const Vec3 at_start = w.origin0 + w.frame0 * (w.frame.transpose() * (centre - w.origin));
    out[k] = wall_surface(w, half, at_start);
  }
  return out;
}

std::vector<OutputMesh> meshes_for(const std::vector<WallSurface>& surfaces,
                                   const Simulation& sim) {
  std::vector<OutputMesh> m;
  for (std::size_t k = 0; k < surfaces.size(); ++k)
    m.push_back({sim.walls[k].name, surfaces[k].mesh.triangles, surfaces[k].mesh.vertices.size(),
                 surfaces[k].shape, surfaces[k].one_sided});
  return m;
}

std::vector<std::vector<Vec3>> mesh_vertices(const Simulation& sim,
                                             const std::vector<WallSurface>& surfaces) {
  std::vector<std::vector<Vec3>> out;
  for (std::size_t k = 0; k < surfaces.size(); ++k) {
    const Wall& w = sim.walls[k];
    std::vector<Vec3>& v = out.emplace_back();
    v.reserve(surfaces[k].mesh.vertices.size());
    for (const Vec3& x : surfaces[k].mesh.vertices) v.push_back(w.origin + w.frame * x);
  }
  return out;
}

std::vector<std::string> contact_bodies(const Scenario& s) {
  std::vector<std::string> names;
  if (s.output.body_contacts)
    for (const BodySpec& b : s.bodies) names.push_back(b.name);
  return names;
}

// The contacts of the last pass by wall, then grain id (the records come by wall, then slot).
std::vector<OutputContact> body_contacts(const Simulation& sim) {
  std::vector<const ContactRecord*> by_id;
  by_id.reserve(sim.contact_records().size());
  for (const ContactRecord& r : sim.contact_records()) by_id.push_back(&r);
  const std::int64_t* id = sim.grains.id.data();
  std::stable_sort(by_id.begin(), by_id.end(),
                   [id](const ContactRecord* a, const ContactRecord* b) {
                     return a->wall != b->wall ? a->wall < b->wall : id[a->grain] < id[b->grain];
                   });
  std::vector<OutputContact> out;
  out.reserve(by_id.size());
  for (const ContactRecord* r : by_id)
    out.push_back(
        {sim.walls[r->wall].body, id[r->grain], r->point, r->normal, r->force, r->overlap});
  return out;
}

std::int64_t every(double interval, double fallback, double dt) {
  const double i = interval > 0 ? interval : fallback;
  return std::max<std::int64_t>(1, std::llround(i / dt));
}

}  // namespace

void prepare_output_folder(const std::filesystem::path& dir, const std::string& option) {
  namespace fs = std::filesystem;
  const std::string where = option + " " + dir.string();
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(where + ": exists and is not a folder; give a folder for the run's files");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(where + ": cannot create the folder: " + ec.message());
  // root may write where the permission bits say no, and a read-only mount refuses everyone:
  // try it
  const fs::path probe = dir / ".regolith_write_test";
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (f == nullptr)
    throw InputError(where + ": cannot write in the folder: " + std::strerror(errno));
  std::fclose(f);
  fs::remove(probe, ec);
}

int command_validate(const std::string& file, const std::vector<std::string>& overrides) {
  const Scenario s = load_scenario(file, overrides);
  const Particles masses = grain_masses(s);
  const TimestepInputs in = timestep_inputs(s);
  const DerivedTimestep d = derive_timestep(in, masses);
  std::cerr << speed_warnings(initial_speeds(s), d, in);
  check_sensor_rates(s, d.dt);
  check_periodic_box(s, masses.radius, d.skin);
  std::cout << "scenario " << s.path.string() << " is valid: '" << s.name << "', " << masses.size()
            << " grains, " << s.walls.size() << " walls, " << s.bodies.size() << " dynamic bodies, "
            << s.joints.size() << " joints, " << s.materials.size() << " materials, duration "
            << s.duration << " s\n"
            << describe(d, in, s.contact.k_t_over_k_n, s.duration);
  for (const BodySpec& b : s.bodies) {
    const Eigen::SelfAdjointEigenSolver<Mat3> es(b.inertia);
    const Vec3 m = es.eigenvalues();
    std::cout << "body '" << b.name << "': mass " << b.mass << " kg, centre of mass (" << b.com.x()
              << ", " << b.com.y() << ", " << b.com.z() << ") m, principal moments (" << m.x()
              << ", " << m.y() << ", " << m.z() << ") kg m^2\n";
  }
  for (const JointSpec& j : s.joints) {
    if (j.law_kind != AxialLawKind::kHysteretic) continue;
    const HystereticSpringLaw& h = j.spring;
    std::cout << "joint '" << j.name << "': hysteretic spring, locked below " << h.threshold
              << " N; compressing " << h.compressing(0) << " -> " << h.compressing(h.stroke)
              << " N, extending " << h.extending(0) << " -> " << h.extending(h.stroke)
              << " N over a stroke of " << h.stroke << " m\n";
  }
  for (const ProbeSpec& p : s.probes) {
    if (p.type != "touchdown") continue;
    std::cout << "touchdown probe '" << p.name << "': head '" << p.head << "' under '"
              << p.spacecraft << "' on joint '" << p.joint << "', spacecraft speed sampled at "
              << p.speed_time << " s\n";
    if (p.speed_time > s.duration)
      std::cerr << "warning: touchdown probe '" << p.name << "': speed_time " << p.speed_time
                << " s is after the end of the run (" << s.duration
                << " s): its summary will have no spacecraft speed unless a restart extends it\n";
  }
  for (const ThrusterSpec& t : s.thrusters)
    std::cout << "thruster '" << t.name << "' on body '" << s.bodies[t.body].name << "': force ("
              << t.force.x() << ", " << t.force.y() << ", " << t.force.z() << ") N, torque ("
              << t.torque.x() << ", " << t.torque.y() << ", " << t.torque.z()
              << ") N m in the body frame, on "
              << (t.trigger == ThrusterTrigger::kTime
                      ? "at "
                      : "after the first contact of '" + s.bodies[t.trigger_body].name + "' + ")
              << t.start << " s for " << t.duration << " s, off by " << t.stop << " s\n";
  return 0;
}

namespace {

std::string joined(const std::vector<std::string>& words) {
  std::string s;
  for (std::size_t k = 0; k < words.size(); ++k)
    s += (k == 0 ? "" : k + 1 == words.size() ? " and " : ", ") + words[k];
  return s;
}

// A restart continues only the run the checkpoint belongs to, unless the user asks otherwise.
void check_same_scenario(const RunOptions& o, const Scenario& s, const CheckpointState& c,
                         const ScenarioFingerprint& now) {
  if (c.fingerprint.parts.empty()) {
    std::cerr << "warning: " << o.restart
              << " records no scenario fingerprint (written before regolith recorded one): "
                 "the scenario is not compared with the one that wrote it\n";
    return;
  }
  const std::vector<std::string> differ = fingerprint_differences(c.fingerprint, now);
  if (differ.empty()) return;
  if (o.allow_changed_scenario) {
    std::cerr << "warning: the checkpoint was written under another scenario (" << joined(differ)
              << " differ); continuing under " << s.path.string()
              << " as asked (--allow-changed-scenario)\n";
    return;
  }
  throw InputError(o.restart, "", "",
                   "the checkpoint was written under another scenario, which differs from " +
                       s.path.string() + " in its " + joined(differ) +
                       ". Restart with the scenario that wrote it (the duration and the output "
                       "may change), or give --allow-changed-scenario to continue under this "
                       "one");
}

int run_scenario(const RunOptions& o) {
  namespace fs = std::filesystem;
  Scenario s = load_scenario(o.scenario, o.overrides);
  const int threads = o.threads > 0 ? o.threads : s.threads;
  prepare_output_folder(o.out_dir, "--out");  // before a bed is settled for minutes
  const std::vector<InitialSpeed> speeds = initial_speeds(s);

  std::cerr << "regolith: scenario '" << s.name << "' (" << s.path.string() << "), " << threads
            << " thread(s)\n";
  BedProgress settle_line(s.bed);
  Setup setup = build_setup(
      s, threads,
      [&](SettlePhase phase, double t, double bound, long long step, double ke, double thr) {
        if (const int signal = interrupt_signal()) {
          settle_line.finish();
          throw Interrupted{signal, {}};
        }
        settle_line.update(phase, t, bound, step, ke, thr);
      });
  settle_line.finish();
  Simulation& sim = *setup.sim;
  if (s.bed.enabled)
    std::cerr << "regolith: bed of " << setup.bed_grains - setup.file_grains << " grains "
              << (setup.bed_from_cache ? "loaded from " + s.bed.save : "settled") << "\n";
  if (setup.file_grains > 0)
    std::cerr << "regolith: " << setup.file_grains << " grains from " << s.grains_file << "\n";
  std::cerr << describe(setup.timestep, timestep_inputs(s), s.contact.k_t_over_k_n, s.duration)
            << speed_warnings(speeds, setup.timestep, timestep_inputs(s));
  // of the grains as the scenario makes them, before a checkpoint replaces their state
  const ScenarioFingerprint fingerprint = scenario_fingerprint(s, sim.grains, setup.timestep);

  std::vector<PenetrationProbe> probes;
  std::vector<TouchdownProbe> touchdowns;
  std::vector<BounceProbe> bounces;
  for (const ProbeSpec& p : s.probes) {
    if (p.type == "bounce") {
      bounces.push_back(make_bounce(p, s, setup));
      continue;
    }
    if (p.type != "touchdown") {
      probes.push_back(make_probe(p, s, setup));
      continue;
    }
    touchdowns.push_back(make_touchdown(p, s, setup));
    if (p.speed_time > s.duration)
      std::cerr << "warning: touchdown probe '" << p.name << "': speed_time " << p.speed_time
                << " s is after the end of the run (" << s.duration
                << " s): the summary will have no spacecraft speed\n";
  }

  std::string stem = s.name, restart_suffix;  // restart_suffix: --restart-new-file's
  std::int64_t continue_after = -1;  // a restart's step, when it continues the run's own files
  if (!o.restart.empty()) {
    const CheckpointState c = read_checkpoint(o.restart);
    check_same_scenario(o, s, c, fingerprint);
    // (another thread count is no warning: results are bit-identical for any, and a run may
    // change its count between steps, simulation.adapt_threads)
    bool walls_differ = false;
    for (const auto& w : c.walls)
      walls_differ = walls_differ || (w.state.history.size() > 0 &&
                                      w.state.history.layout() != sim.history_layout());
    if (c.pairs.history.layout() != sim.history_layout() || walls_differ)
      throw InputError(o.restart, "", "",
                       "the checkpoint's contact history keeps " +
                           c.pairs.history.layout().names() + ", the scenario's sub-models keep " +
                           sim.history_layout().names() +
                           ": it was written under another contact law");
    sim.restore(c);
    for (TouchdownProbe& t : touchdowns) {
      const auto kept = std::find_if(c.probes.begin(), c.probes.end(),
                                     [&](const auto& r) { return r.name == t.name(); });
      if (kept != c.probes.end())
        t.restore(kept->state);
      else
        std::cerr << "warning: " << o.restart << " holds no record of touchdown probe '" << t.name()
                  << "': its summary covers only the run from t = " << c.time << " s\n";
    }
    for (BounceProbe& b : bounces) {
      const auto kept = std::find_if(c.bounce_probes.begin(), c.bounce_probes.end(),
                                     [&](const auto& r) { return r.name == b.name(); });
      if (kept != c.bounce_probes.end())
        b.restore(kept->state);
      else
        std::cerr << "warning: " << o.restart << " holds no record of bounce probe '" << b.name()
                  << "': its table covers only the run from t = " << c.time << " s\n";
    }
    if (o.restart_new_file) {
      restart_suffix = "_from_step_" + std::to_string(c.step);
      stem += restart_suffix;
    } else {
      continue_after = c.step;
    }
  }
  std::ostringstream header;
  header << "# resolved scenario of regolith run '" << s.name
         << "'\n# derived: k_n = " << setup.timestep.k_n << " N/m, dt = " << setup.timestep.dt
         << " s, skin = " << setup.timestep.skin << " m\n"
         << with_derived_step(s.resolved_toml, setup.timestep.k_n, setup.timestep.dt) << "\n";
  std::vector<std::string> material_names;
  for (const Material& m : s.materials) material_names.push_back(m.name);
  const std::vector<std::string> recorded_bodies = contact_bodies(s);
  std::vector<NamedGrain> named;  // grain_position/NAME, ... (docs/output.md)
  for (std::size_t k = 0; k < s.grains.size(); ++k)
    if (!s.grains[k].name.empty()) named.push_back({s.grains[k].name, setup.named_grain[k]});
  const TimeSeries series(sim, std::move(probes), std::move(named));
  const std::vector<WallSurface> surfaces = wall_surfaces(sim);
  std::vector<SensorStream> sensors = sensor_streams(sim);
  for (SensorStream& st : sensors) st.csv_suffix = restart_suffix;
  // a continued file keeps no summary of the attempt it continues until this run writes its own
  if (continue_after >= 0) remove_run_summary(fs::path(o.out_dir) / (stem + ".h5"));
  std::unique_ptr<RunOutput> out;
  try {
    out = std::make_unique<RunOutput>(o.out_dir, stem, header.str(), material_names, sim.grains,
                                      grain_fields(sim.settings().box.any()), series.columns(),
                                      meshes_for(surfaces, sim), recorded_bodies,
                                      std::move(sensors), continue_after);
  } catch (const std::invalid_argument& e) {
    if (continue_after < 0) throw;
    throw InputError(std::string(e.what()) +
                     "; give --restart-new-file to write the continuation to a new file");
  }
  if (out->continued())
    std::cerr << "regolith: continuing " << out->h5_path().string() << " after step "
              << continue_after << " (its later snapshots and rows, if any, are dropped)\n";

  const double dt = sim.settings().dt;
  const std::int64_t total_steps = std::llround(s.duration / dt);
  const std::int64_t snap_every = every(s.output.snapshot_interval, s.duration / 50, dt);
  const std::int64_t row_every = every(s.output.timeseries_interval, s.duration / 1000, dt);
  const std::int64_t ckpt_every = every(s.output.checkpoint_interval, s.duration / 10, dt);
  const fs::path ckpt_path = fs::path(o.out_dir) / (s.name + "_checkpoint.h5");
  using Clock = std::chrono::steady_clock;
  const double ckpt_wall = s.output.checkpoint_wall_interval;  // s of wall-clock time; 0 = off
  Clock::time_point last_ckpt = Clock::now();

  const bool record_contacts = !recorded_bodies.empty();
  // record the contacts only in the force pass of a step that ends on a snapshot
  auto arm_recording = [&](std::int64_t next) {
    if (record_contacts) sim.set_contact_recording(next % snap_every == 0 || next == total_steps);
  };
  bool checkpoint_written = false;  // by this run (a file of that name may be an older run's)
  // The run file first, so that it holds every step up to the checkpoint's: a restart from it
  // continues the file without a gap.
  auto checkpoint = [&] {
    out->flush();
    CheckpointState c = sim.checkpoint(s.resolved_toml);
    c.fingerprint = fingerprint;
    for (const TouchdownProbe& t : touchdowns) c.probes.push_back({t.name(), t.record()});
    for (const BounceProbe& b : bounces) c.bounce_probes.push_back({b.name(), b.record()});
    write_checkpoint(ckpt_path, c);
    checkpoint_written = true;
    last_ckpt = Clock::now();
  };
  auto emit = [&](std::int64_t k) {
    ScopedStage st(sim.profile(), Stage::kOutput);
    for (TouchdownProbe& t : touchdowns) t.observe(sim);  // every step, before a checkpoint
    for (BounceProbe& b : bounces) b.observe(sim);
    // every sample the sensors closed in the step, before a checkpoint keeps their state
    for (std::size_t m = 0; m < sim.sensor_samples().size(); ++m) {
      for (const ImuSample& sample : sim.sensor_samples()[m])
        out->append_sensor_row(m, sample.time, sample.step, sensor_row(sample));
      sim.sensor_samples()[m].clear();
    }
    if (k % row_every == 0) out->append_row(sim.time(), k, series.row());
    if (k % snap_every == 0) {
      out->write_snapshot(sim.time(), k, sim.grains, mesh_vertices(sim, surfaces));
      if (record_contacts && k > 0) out->write_contacts(sim.time(), k, body_contacts(sim));
    }
    if ((k % ckpt_every == 0 && k > 0) ||
        (ckpt_wall > 0 &&
         std::chrono::duration<double>(Clock::now() - last_ckpt).count() >= ckpt_wall))
      checkpoint();
  };
  // The state a run ends on, whatever its step: a snapshot (with the contacts, if the last pass
  // recorded them) and a row unless the file has them already, and the checkpoint.
  auto finish = [&](bool contacts_recorded) {
    const std::int64_t k = sim.step_index();
    if (out->last_snapshot_step() != k) {
      out->write_snapshot(sim.time(), k, sim.grains, mesh_vertices(sim, surfaces));
      if (record_contacts && contacts_recorded)
        out->write_contacts(sim.time(), k, body_contacts(sim));
    }
    if (out->last_row_step() != k) out->append_row(sim.time(), k, series.row());
    checkpoint();
  };
  if (o.restart.empty()) {
    emit(sim.step_index());
  } else if (out->last_snapshot_step() != sim.step_index()) {
    // a snapshot at the restart time: the file may lack one (a wall-clock or interrupt
    // checkpoint falls between snapshots, or the file is new)
    out->write_snapshot(sim.time(), sim.step_index(), sim.grains, mesh_vertices(sim, surfaces));
  }
  ProgressLine line("run", s.duration, s.output.progress_interval);
  sim.profile().reset();
  const auto t0 = Clock::now();
  const std::int64_t first = sim.step_index();
  int signal = 0;
  try {
    while (sim.step_index() < total_steps) {
      if ((signal = interrupt_signal()) != 0) break;  // at the end of the step before
      arm_recording(sim.step_index() + 1);
      const std::int64_t renewed = sim.bed_refreshes();
      sim.step();
      if (sim.bed_refreshes() != renewed)
        std::cerr << "regolith: t = " << sim.time() << " s: fresh bed under body '"
                  << sim.bodies()->spec(std::size_t(sim.settings().follow)).name
                  << "', a box length from where it last touched the ground ([periodic] "
                     "fresh_bed; renewal "
                  << sim.bed_refreshes() << ")\n";
      emit(sim.step_index());
      line.update(sim.time(), sim.step_index(), sim.grains.size());
    }
  } catch (const InstabilityError& e) {
    line.finish();
    out->flush();
    std::cerr << "error: " << e.what() << "\n";
    if (checkpoint_written)
      std::cerr << "The last good checkpoint is kept: " << ckpt_path.string() << "\n";
    else if (!o.restart.empty())
      std::cerr << "No checkpoint was written since the restart; the one restarted from is "
                << o.restart << "\n";
    else
      std::cerr << "No checkpoint was written before the instability (the first was due at t = "
                << ckpt_every * dt << " s; output.checkpoint_interval sets the interval)\n";
    return 3;
  }
  line.finish();
  const std::int64_t k = sim.step_index();
  finish(k == total_steps || k % snap_every == 0);
  const fs::path h5 = out->h5_path(), xdmf = out->xdmf_path(), csv = out->csv_path();
  std::vector<fs::path> sensor_csvs;
  for (std::size_t m = 0; m < sim.sensors().size(); ++m)
    sensor_csvs.push_back(out->sensor_csv_path(m));
  out.reset();  // closes the run file: every reader opens it now, without SWMR or h5clear
  if (signal != 0) {
    std::cerr << "regolith: " << signal_name(signal) << ": stopped at t = " << sim.time()
              << " s, step " << k << " of " << total_steps << "; closed " << h5.string()
              << "\nregolith: checkpoint written: " << ckpt_path.string()
              << "\nregolith: resume with: regolith run " << o.scenario << " --out " << o.out_dir;
    for (const std::string& set : o.overrides) std::cerr << " --set '" << set << "'";
    std::cerr << " --restart " << ckpt_path.string() << "\n";
    return 128 + signal;  // the shell's code for a process ended by that signal
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double steps = double(sim.step_index() - first);
  std::cerr << "regolith: " << steps << " steps of " << sim.grains.size() << " grains in " << wall
            << " s: " << steps * sim.grains.size() / std::max(wall, 1e-9) << " particle-steps/s\n";
  if (const RigidBodies* rb = sim.bodies())
    for (std::size_t b = 0; b < rb->size(); ++b) {
      const Vec3 x = rb->com(b), v = rb->velocity(b);
      std::cerr << "regolith: body '" << rb->spec(b).name << "' ends at (" << x.x() << ", " << x.y()
                << ", " << x.z() << ") m moving at |v| = " << v.norm() << " m/s, spinning at "
                << rb->spin(b).norm() << " rad/s\n";
    }
  for (const auto& p : series.probes()) {
    std::cerr << "regolith: final penetration depth of '" << p.name << "' = " << penetration(sim, p)
              << " m\n";
  }
  std::vector<SummaryGroup> summaries;
  for (const TouchdownProbe& t : touchdowns)
    summaries.push_back(touchdown_summary(t.name(), t.summary(sim)));
  for (const BounceProbe& b : bounces) {
    const std::vector<Bounce>& table = b.record().bounces;
    summaries.push_back(bounce_summary(b.name(), sim.bodies()->spec(b.body()).name, table));
    write_summary_table_csv(fs::path(o.out_dir) / (stem + "_" + b.name() + ".csv"),
                            summaries.back());
  }
  if (!summaries.empty()) write_run_summary(h5, summaries);
  for (const SummaryGroup& g : summaries)
    if (g.kind != "bounce") print_summary(std::cout, g);
  for (const BounceProbe& b : bounces) print_bounces(std::cout, b.name(), b.record().bounces);
  if (sim.skipped_steps() > 0)
    std::cerr << "regolith: ballistic skip: " << sim.skipped_steps() << " of " << steps
              << " steps moved the bodies alone (grains at rest or in free flight, bodies clear "
                 "of them)\n";
  if (sim.governor().max_threads() > 1)
    std::cerr << "regolith: " << sim.governor().report() << "\n";
  if (o.profile) {
    Profile& pr = sim.profile();
    for (int k = 0; k < int(Stage::kCount); ++k)
      std::cerr << "  " << kStageNames[k] << ": " << pr.seconds(Stage(k)) << " s ("
                << 100 * pr.seconds(Stage(k)) / std::max(pr.total(), 1e-12) << "%)\n";
  }
  std::cout << "wrote " << h5.string() << ", " << xdmf.string() << ", " << csv.string() << ", ";
  for (const fs::path& p : sensor_csvs) std::cout << p.string() << ", ";
  std::cout << ckpt_path.string() << "\n";
  return 0;
}

}  // namespace

int command_run(const RunOptions& o) {
  const InterruptHandlers interrupts;  // SIGINT, SIGTERM: the run stops at the end of a step
  try {
    return run_scenario(o);
  } catch (const Interrupted& i) {
    report_interrupted_settling(i);
    return 128 + i.signal;
  }
}

}  // namespace regolith
