// Choice of the normal stiffness k_n and of the time step (thesis Sec. 1.3 and 2.3.3):
//   Eq. 1.13  k_n = m (v_max / x_max)^2               (kinetic regime)
//   Eq. 1.14  k_n = phi rho g H s^2 / x_max           (overburden regime)
//   the larger of the two is used, and dt resolves the shortest contact with >= 30 steps
//   (Eq. 2.1 and Sec. 2.3.3), the shortest being two of the lightest grains with no damping,
//   t_c = pi sqrt(mu / k_n).
#pragma once

#include <string>

#include "granular/particles.hpp"
#include "io/scenario.hpp"

namespace regolith {

struct DerivedTimestep {
  double k_n = 0;             // N/m, in use
  double k_n_kinetic = 0;     // N/m, Eq. 1.13 (0 if v_max is not given)
  double k_n_overburden = 0;  // N/m, Eq. 1.14 (0 without gravity or bed height)
  bool k_n_given = false;
  double typical_mass = 0;      // kg, mean mass of the bed grains (thesis Sec. 2.3.3)
  double smallest_radius = 0;   // m
  double median_radius = 0;     // m
  double bed_height = 0;        // m, used in Eq. 1.14
  double shortest_contact = 0;  // s, pi sqrt(mu_min / k_n)
  double dt = 0;                // s, in use
  bool dt_given = false;
  double steps_per_contact = 0;
  double expected_overlap_kinetic = 0;     // m, v_max sqrt(m / k_n)
  double expected_overlap_overburden = 0;  // m, phi rho g H s^2 / k_n
  double skin = 0;                         // m
};

// `grains` holds the radii and masses the run will have (positions are not needed).
// Throws InputError when k_n cannot be derived or dt resolves a contact too coarsely.
DerivedTimestep derive_timestep(const Scenario& s, const Particles& grains);

// Human-readable summary, one quantity a line with its unit (printed by `regolith validate`).
std::string describe(const DerivedTimestep& d, const Scenario& s);

}  // namespace regolith
