// A rigid body's closed meshes against a fixed plane that stops bodies (a wall with
// `body_contact = true`): lander tests without grains, on a rigid floor or slope. One soft
// contact per body and plane, with the grains' contact law (granular/contact_kernel.hpp: Hooke
// normal with the onset resolved within the step, linear-history tangential spring and Coulomb
// slider) between the body's wall material and the plane's:
//  - overlap: the depth of the body's deepest mesh vertex below the plane (negative: a gap, which
//    the kernel closes within the step as it does a grain's);
//  - contact point: the depth-weighted centroid of the vertices below the plane, or, before any
//    is, the mean of those within 1e-9 of the body's size of the deepest (a flat face falling
//    flat touches at its centre);
//  - reduced mass: the body's effective mass along the normal at that point,
//    1/m = 1/M + (r x n) . I^-1 (r x n) (Stronge 2000, Impact Mechanics, Sec. 5.1), so that a
//    face or an edge landing with its contact point below the centre of mass rebounds with the
//    material's restitution exactly (the kernel's, within 0.6% at 30 steps per contact);
//  - stiffness: `body_k_n`, or by default the one that makes a flat impact of the body's mass
//    last 50 steps, k = M (pi / (50 dt))^2 (1 + ln^2 eps / pi^2).
// Vertices alone touch, so a sharp-edged mesh stands on its corners; a flat face on a flat floor
// is exact, a face meeting an edge of a slope is not seen.
#pragma once

#include <vector>

#include "../core/state_archive.hpp"
#include "../core/types.hpp"
#include "../granular/contact_law.hpp"
#include "../walls/wall.hpp"

namespace regolith {

struct FloorContact {
  int body = 0;                // dynamic body
  int wall = 0;                // the plane
  PairParams params;           // the pair's law at the body-floor stiffness
  std::vector<Vec3> vertices;  // m, the body's mesh vertices from its centre of mass, world
                               // axes at t = 0
  double size = 0;             // m, the largest vertex distance from the centre of mass
  ContactHistory history;
  // of the last pass
  Vec3 force = Vec3::Zero();   // N, on the body at the contact point
  Vec3 torque = Vec3::Zero();  // N m, about the body's centre of mass
  double overlap = 0;          // m, depth of the deepest vertex (negative: its height)
  bool touching = false;
};

// The stiffness (N/m) for which a flat impact of mass m (kg) with the restitution of `pair` lasts
// `steps` steps of dt (s): t_c = pi sqrt(m/k) sqrt(1 + ln^2 eps / pi^2) = steps dt, where
// ln^2 eps / pi^2 = beta^2 / (1 - beta^2) and beta = damp_n / (2 sqrt(k_n)) (the pair's dashpot,
// contact_law.hpp: damping_per_sqrt_mass).
double floor_stiffness(double mass, const PairParams& pair, double dt, double steps = 50);

// The pair table's entry of the two materials (k_n and the springs and dashpots of one grain
// pair) at the normal stiffness k (N/m): springs scaled by k / k_n, dashpots by sqrt(k / k_n),
// which keeps the restitution coefficients.
PairParams scaled_pair_params(const PairParams& p, double k);

// The contact of body `fc.body` at pose (centre of mass com, rotation since t = 0 R), moving with
// v and spin w (the half-step velocities of the leapfrog), with inverse mass and world inverse
// inertia, against the plane: sets fc's force, torque, overlap, touching and history.
void floor_contact_pass(FloorContact& fc, const Wall& plane, const Vec3& com, const Mat3& R,
                        const Vec3& v, const Vec3& w, double inv_mass, const Mat3& inv_inertia,
                        double dt);

}  // namespace regolith
