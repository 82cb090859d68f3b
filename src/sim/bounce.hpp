// The bounce probe (`[[probes]] type = "bounce"`): each contact phase of a lander with the ground
// (grains or planes that stop bodies), from the body's contact force, and per phase the
// effective coefficient of restitution (eCOR) that lander studies report (thesis Sec. 6.2.1;
// Thuillet et al. 2018, A&A 615, A41), the energy it gave the grains, and the grains it threw up.
//
// A phase begins at the first step whose contact force on the body is not zero, and ends at the
// last such step before the force has stayed zero for `quiet_time` (a brief second touch does
// not split it). With a bed, a contact force while the body's lowest point is higher than the
// bed surface under its start by more than a grain diameter is not the ground's: ejecta falling
// on the lander or thrown up with it, which neither begin nor prolong a phase. Per phase:
//  - incoming velocity and spin: the body's at the step before first touch; outgoing: at the step
//    after the last contact;
//  - eCOR as the speed ratio |v_out| / |v_in|, the normal one -v_out.n / v_in.n (n against
//    gravity, +z without), and from the total kinetic energy sqrt(E_out / E_in), E = M v^2 / 2 +
//    w . I w / 2;
//  - duration, peak contact force, penetration (how far the body's lowest point went below its
//    height at first touch, along n);
//  - energy: the body's loss (kinetic + potential, in - out) and the work it did on the ground,
//    the integral of -(F . v + T . w) over the phase from its contact force and torque (the two
//    agree to the integration's accuracy when nothing else acts on the body); the grains' gain in
//    kinetic and potential energy, and in the elastic energy their contacts hold
//    (sim/contact_energy.hpp); the rest of the work was dissipated (or is held by grain-wall
//    contacts, not counted);
//  - ejecta at the end of the phase: bed grains whose centre is above the bed surface under the
//    body's first touch by more than the largest bed radius and that move away from it (v.n > 0):
//    their count, mass and mean and largest speed.
// It observes the state after every step (run.cpp), and its record travels in the checkpoint
// (/bounce_probes/NAME): a restarted run reports what the straight run would have.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "../core/state_archive.hpp"
#include "../core/types.hpp"

namespace regolith {

class Simulation;

// One contact phase. NaN for what is not known yet (a phase the run ends in).
struct Bounce {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double touch_time = kNaN, leave_time = kNaN;              // s
  Vec3 velocity_in = Vec3::Zero(), spin_in = Vec3::Zero();  // m/s, rad/s
  Vec3 velocity_out = Vec3::Constant(kNaN), spin_out = Vec3::Constant(kNaN);
  double energy_in = 0, energy_out = kNaN;        // J, kinetic (translational + rotational)
  double potential_in = 0, potential_out = kNaN;  // J, M g.x (from the origin)
  double normal_ratio = kNaN;                     // 1, -v_out.n / v_in.n
  double peak_force = 0;                          // N
  double low_at_touch = 0;                        // m, the lowest point along n at first touch
  double penetration = 0;                         // m, below it, the deepest so far
  double work_on_ground = 0;                      // J, -int (F.v + T.w) dt so far
  double grain_energy_in = 0, grain_energy_out = kNaN;  // J, grains' kinetic + potential
  // J, held by the grain-grain contacts' springs (sim/contact_energy.hpp; NaN where not counted)
  double elastic_in = 0, elastic_out = kNaN;
  double ejecta_count = 0, ejecta_mass = 0;            // 1, kg
  double ejecta_mean_speed = 0, ejecta_max_speed = 0;  // m/s

  double duration() const { return leave_time - touch_time; }
  double speed_ratio() const { return velocity_out.norm() / velocity_in.norm(); }
  double energy_ratio() const { return std::sqrt(energy_out / energy_in); }
  double body_energy_loss() const { return energy_in + potential_in - energy_out - potential_out; }
  double grain_energy_gain() const { return grain_energy_out - grain_energy_in; }
  double elastic_energy_gain() const { return elastic_out - elastic_in; }
  // the work on the ground that the grains neither carry away nor hold in their contacts
  double dissipated() const { return work_on_ground - grain_energy_gain() - elastic_energy_gain(); }
};

// What the probe has seen so far: its phases, and the state between steps.
struct BounceRecord {
  std::vector<Bounce> bounces;                        // the last one is open while in_contact
  bool in_contact = false;                            // the last phase has not ended
  double last_contact = 0;                            // s, time of the last step with contact force
  Vec3 velocity = Vec3::Zero(), spin = Vec3::Zero();  // of the last observed step
  double energy = 0, potential = 0, grain_energy = 0;  // J, of the last observed step
  double low_point = 0;                                // m, lowest point, last observed step
  std::int64_t observed_steps = 0;

  void serialize(StateArchive& ar);  // a checkpoint's /bounce_probes/NAME
};

class BounceProbe {
 public:
  // body: a dynamic body; quiet_time (s): how long the contact force stays zero before a phase
  // ends; bed_grains: grains with ids [0, bed_grains) are the bed's, surface_z (m) its surface
  // under the body and max_bed_radius (m) its largest radius (no ejecta without bed grains);
  // normal: the ground's outward normal n for the normal eCOR and the ejecta's direction (zero:
  // against gravity, or +z without gravity; a bed on a slope, gravity tilted against its floor,
  // takes the floor's normal).
  BounceProbe(std::string name, int body, double quiet_time, std::int64_t bed_grains,
              double surface_z, double max_bed_radius, const Vec3& normal = Vec3::Zero());

  const std::string& name() const { return name_; }
  int body() const { return body_; }
  // After every step, and once at the start of the run (not again after a restart).
  void observe(const Simulation& sim);
  const BounceRecord& record() const { return record_; }
  void restore(const BounceRecord& r) { record_ = r; }
  // The up direction of a run: against gravity, +z without gravity.
  static Vec3 up(const Simulation& sim);
  // The probe's n: the normal it was given, else up(sim).
  Vec3 normal(const Simulation& sim) const;

 private:
  void end_phase(const Simulation& sim, Bounce& b);

  std::string name_;
  int body_;
  double quiet_time_;
  std::int64_t bed_grains_;
  double surface_z_, max_bed_radius_;
  Vec3 normal_;  // unit, or zero
  BounceRecord record_;
};

}  // namespace regolith
