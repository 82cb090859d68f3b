#include "sim/floor_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "granular/contact_kernel.hpp"

namespace regolith {

namespace {
using FloorLaw =
    ContactLaw<HookeNormal, LinearHistoryTangential, NoRolling, NoTwisting, NoCohesion>;
}  // namespace

double floor_stiffness(double mass, const PairParams& pair, double dt, double steps) {
  const double beta = pair.damp_n / (2.0 * std::sqrt(pair.k_n));
  const double w = kPi / (steps * dt);  // rad/s
  return mass * w * w / (1.0 - beta * beta);
}

PairParams scaled_pair_params(const PairParams& p, double k) {
  PairParams s = p;
  const double f = k / p.k_n, root = std::sqrt(f);
  s.k_n = k;
  s.k_t = p.k_t * f;
  s.damp_n = p.damp_n * root;
  s.damp_t = p.damp_t * root;
  return s;
}

void floor_contact_pass(FloorContact& fc, const Wall& plane, const Vec3& com, const Mat3& R,
                        const Vec3& v, const Vec3& w, double inv_mass, const Mat3& inv_inertia,
                        double dt) {
  const Vec3 up = plane.frame.col(2);  // the plane's normal, towards the side bodies stay on
  const Vec3 p0 = plane.origin;
  double deepest = -std::numeric_limits<double>::infinity();
  for (const Vec3& v0 : fc.vertices) deepest = std::max(deepest, (p0 - (com + R * v0)).dot(up));
  // the contact point, from the centre of mass
  Vec3 lever = Vec3::Zero();
  double weight = 0;
  const double tie = 1e-9 * fc.size;
  for (const Vec3& v0 : fc.vertices) {
    const Vec3 r = R * v0;
    const double depth = (p0 - (com + r)).dot(up);
    const double wk = deepest > 0 ? std::max(0.0, depth) : (depth >= deepest - tie ? 1.0 : 0.0);
    lever += wk * r;
    weight += wk;
  }
  lever /= weight;
  const Vec3 rn = lever.cross(up);
  const double inv_m = inv_mass + rn.dot(inv_inertia * rn);  // 1/kg, along the normal there
  ContactKinematics c;
  c.normal = -up;  // from the body (i) towards the floor (j)
  c.overlap = deepest;
  c.lever_i = lever.norm();
  c.relative_velocity = -(v + w.cross(lever));  // the floor's surface relative to the body's
  c.relative_spin = w;
  c.inv_reduced_mass = inv_m;
  c.reduced_mass = 1.0 / inv_m;
  c.reduced_inertia = 1.0 / up.dot(inv_inertia * up);
  c.effective_radius = c.hertz_radius = fc.size;
  const ContactResult res = contact_kernel<FloorLaw>(fc.params, c, fc.history, dt);
  fc.overlap = deepest;
  fc.touching = res.touching;
  if (!res.touching) {
    fc.history = ContactHistory{};
    fc.force.setZero();
    fc.torque.setZero();
    return;
  }
  fc.force = res.force;
  fc.torque = lever.cross(res.force) + res.couple;
}

}  // namespace regolith
