#include "sim/bounce.hpp"

#include <algorithm>
#include <cmath>

#include "sim/contact_energy.hpp"
#include "sim/recorders.hpp"
#include "sim/simulation.hpp"

namespace regolith {

namespace {

// J: kinetic (translational + rotational) and potential (-m g.x) energy of the grains
void grain_energy(const Simulation& sim, double& kinetic, double& potential) {
  const Particles& p = sim.grains;
  const Vec3 g = sim.settings().gravity;
  kinetic = potential = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.inv_mass[i] == 0) continue;  // fixed grains hold no energy
    kinetic += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
    if (p.inv_inertia[i] > 0) kinetic += 0.5 * p.spin[i].squaredNorm() / p.inv_inertia[i];
    potential -= p.mass[i] * g.dot(p.position[i]);
  }
}

}  // namespace

Vec3 BounceProbe::up(const Simulation& sim) {
  const Vec3 g = sim.settings().gravity;
  return g.norm() > 0 ? Vec3(-g.normalized()) : Vec3(Vec3::UnitZ());
}

Vec3 BounceProbe::normal(const Simulation& sim) const {
  return normal_.squaredNorm() > 0 ? normal_ : up(sim);
}

BounceProbe::BounceProbe(std::string name, int body, double quiet_time, std::int64_t bed_grains,
                         double surface_z, double max_bed_radius, const Vec3& normal)
    : name_(std::move(name)),
      body_(body),
      quiet_time_(quiet_time),
      bed_grains_(bed_grains),
      surface_z_(surface_z),
      max_bed_radius_(max_bed_radius),
      normal_(normal.squaredNorm() > 0 ? Vec3(normal.normalized()) : Vec3::Zero()) {}

// The state after the contact's last step: outgoing motion and energies, the grains' gain and
// the ejecta (replaced if the contact resumes within the quiet time).
void BounceProbe::end_phase(const Simulation& sim, Bounce& b) {
  const RigidBodies& rb = *sim.bodies();
  const std::size_t k = std::size_t(body_);
  b.velocity_out = rb.velocity(k);
  b.spin_out = rb.spin(k);
  b.energy_out = record_.energy;
  const Vec3 n = normal(sim);
  b.normal_ratio = -b.velocity_out.dot(n) / b.velocity_in.dot(n);
  b.potential_out = record_.potential;
  double kinetic, potential;
  grain_energy(sim, kinetic, potential);
  b.grain_energy_out = kinetic + potential;
  b.elastic_out = grain_contact_elastic_energy(sim);
  // grains above the surface by more than a grain, moving away from it
  const Particles& p = sim.grains;
  const double height = surface_z_ + max_bed_radius_;
  b.ejecta_count = b.ejecta_mass = b.ejecta_mean_speed = b.ejecta_max_speed = 0;
  for (std::size_t i = 0; bed_grains_ > 0 && i < p.size(); ++i) {
    if (p.id[i] < 0 || p.id[i] >= bed_grains_) continue;
    if (p.position[i].z() <= height || p.velocity[i].dot(n) <= 0) continue;
    const double speed = p.velocity[i].norm();
    b.ejecta_count += 1;
    b.ejecta_mass += p.mass[i];
    b.ejecta_mean_speed += speed;
    b.ejecta_max_speed = std::max(b.ejecta_max_speed, speed);
  }
  if (b.ejecta_count > 0) b.ejecta_mean_speed /= b.ejecta_count;
}

void BounceProbe::observe(const Simulation& sim) {
  const RigidBodies& rb = *sim.bodies();
  const std::size_t k = std::size_t(body_);
  const StepDiagnostics& d = sim.diagnostics();
  const Vec3 f = d.body_force[k], t = d.body_torque[k];
  const Vec3 v = rb.velocity(k), w = rb.spin(k);
  const double mass = rb.spec(k).mass;
  const double energy = 0.5 * mass * v.squaredNorm() + 0.5 * w.dot(rb.inertia_world(k) * w);
  const double potential = -mass * sim.settings().gravity.dot(rb.com(k));
  const bool first = record_.observed_steps == 0;
  BounceRecord& r = record_;
  const double low = body_lowest_point(sim, body_);
  // with a bed: grains touching a body whose lowest point is above the bed surface by more than
  // a grain diameter are ejecta falling on it or thrown at it, not the ground
  const bool aloft = bed_grains_ > 0 && low > surface_z_ + 2 * max_bed_radius_;
  const bool contact = (f.squaredNorm() > 0 || t.squaredNorm() > 0) && !aloft;
  if (contact && !first) {
    if (!r.in_contact) {  // a new phase: what the body brought, from the step before
      Bounce b;
      b.touch_time = sim.time();
      b.velocity_in = r.velocity;
      b.spin_in = r.spin;
      b.energy_in = r.energy;
      b.potential_in = r.potential;
      b.low_at_touch = r.low_point;
      double kinetic, pot;
      grain_energy(sim, kinetic, pot);
      b.grain_energy_in = kinetic + pot;
      b.elastic_in = grain_contact_elastic_energy(sim);
      r.bounces.push_back(b);
      r.in_contact = true;
    }
    Bounce& b = r.bounces.back();
    if (!std::isnan(b.leave_time)) {  // open again: it had ended within the quiet time
      b.leave_time = b.energy_out = b.potential_out = b.grain_energy_out = Bounce::kNaN;
      b.elastic_out = Bounce::kNaN;
      b.normal_ratio = Bounce::kNaN;
      b.velocity_out = b.spin_out = Vec3::Constant(Bounce::kNaN);
      b.ejecta_count = b.ejecta_mass = b.ejecta_mean_speed = b.ejecta_max_speed = 0;
    }
    b.peak_force = std::max(b.peak_force, f.norm());
    b.work_on_ground -= (f.dot(v) + t.dot(w)) * sim.settings().dt;
    b.penetration = std::max(b.penetration, b.low_at_touch - low);
    r.last_contact = sim.time();
  } else if (r.in_contact) {
    Bounce& b = r.bounces.back();
    r.energy = energy;
    r.potential = potential;
    if (std::isnan(b.leave_time)) {  // the first step without contact: the candidate end
      b.leave_time = r.last_contact;
      end_phase(sim, b);
    }
    if (sim.time() - r.last_contact >= quiet_time_) r.in_contact = false;
  }
  r.velocity = v;
  r.spin = w;
  r.energy = energy;
  r.potential = potential;
  r.low_point = low;
  ++r.observed_steps;
}

void BounceRecord::serialize(StateArchive& ar) {
  std::vector<double> touch, leave, e_in, e_out, p_in, p_out, peak, low, pen, work, g_in, g_out,
      count, mass, mean, max, ratio, el_in, el_out;
  std::vector<Vec3> v_in, w_in, v_out, w_out;
  if (!ar.reading())
    for (const Bounce& b : bounces) {
      touch.push_back(b.touch_time);
      leave.push_back(b.leave_time);
      v_in.push_back(b.velocity_in);
      w_in.push_back(b.spin_in);
      v_out.push_back(b.velocity_out);
      w_out.push_back(b.spin_out);
      e_in.push_back(b.energy_in);
      e_out.push_back(b.energy_out);
      p_in.push_back(b.potential_in);
      p_out.push_back(b.potential_out);
      ratio.push_back(b.normal_ratio);
      peak.push_back(b.peak_force);
      low.push_back(b.low_at_touch);
      pen.push_back(b.penetration);
      work.push_back(b.work_on_ground);
      g_in.push_back(b.grain_energy_in);
      g_out.push_back(b.grain_energy_out);
      el_in.push_back(b.elastic_in);
      el_out.push_back(b.elastic_out);
      count.push_back(b.ejecta_count);
      mass.push_back(b.ejecta_mass);
      mean.push_back(b.ejecta_mean_speed);
      max.push_back(b.ejecta_max_speed);
    }
  ar.field("touch_time", touch, "s");
  ar.field("leave_time", leave, "s");
  ar.field("velocity_in", v_in, "m/s");
  ar.field("spin_in", w_in, "rad/s");
  ar.field("velocity_out", v_out, "m/s");
  ar.field("spin_out", w_out, "rad/s");
  ar.field("energy_in", e_in, "J");
  ar.field("energy_out", e_out, "J");
  ar.field("potential_in", p_in, "J");
  ar.field("potential_out", p_out, "J");
  ar.field("normal_ratio", ratio, "1");
  ar.field("peak_force", peak, "N");
  ar.field("low_at_touch", low, "m");
  ar.field("penetration", pen, "m");
  ar.field("work_on_ground", work, "J");
  ar.field("grain_energy_in", g_in, "J");
  ar.field("grain_energy_out", g_out, "J");
  // (checkpoints written before the elastic energy was counted have no such fields)
  if (!ar.reading() || ar.has("elastic_energy_in")) {
    ar.field("elastic_energy_in", el_in, "J");
    ar.field("elastic_energy_out", el_out, "J");
  }
  ar.field("ejecta_count", count, "1");
  ar.field("ejecta_mass", mass, "kg");
  ar.field("ejecta_mean_speed", mean, "m/s");
  ar.field("ejecta_max_speed", max, "m/s");
  std::int64_t open = in_contact, steps = observed_steps;
  ar.field("in_contact", open, "1");
  ar.field("last_contact", last_contact, "s");
  ar.field("velocity", velocity, "m/s");
  ar.field("spin", spin, "rad/s");
  ar.field("energy", energy, "J");
  ar.field("potential", potential, "J");
  ar.field("grain_energy", grain_energy, "J");
  ar.field("low", low_point, "m");
  ar.field("observed_steps", steps, "1");
  if (!ar.reading()) return;
  in_contact = open != 0;
  observed_steps = steps;
  bounces.assign(touch.size(), Bounce{});
  for (std::size_t i = 0; i < bounces.size(); ++i) {
    Bounce& b = bounces[i];
    b.touch_time = touch[i];
    b.leave_time = leave[i];
    b.velocity_in = v_in[i];
    b.spin_in = w_in[i];
    b.velocity_out = v_out[i];
    b.spin_out = w_out[i];
    b.energy_in = e_in[i];
    b.energy_out = e_out[i];
    b.potential_in = p_in[i];
    b.potential_out = p_out[i];
    b.normal_ratio = ratio[i];
    b.peak_force = peak[i];
    b.low_at_touch = low[i];
    b.penetration = pen[i];
    b.work_on_ground = work[i];
    b.grain_energy_in = g_in[i];
    b.grain_energy_out = g_out[i];
    const bool elastic = el_in.size() == bounces.size() && el_out.size() == bounces.size();
    b.elastic_in = elastic ? el_in[i] : Bounce::kNaN;
    b.elastic_out = elastic ? el_out[i] : Bounce::kNaN;
    b.ejecta_count = count[i];
    b.ejecta_mass = mass[i];
    b.ejecta_mean_speed = mean[i];
    b.ejecta_max_speed = max[i];
  }
}

}  // namespace regolith
