#include "sim/timestep.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "granular/contact_law.hpp"

namespace regolith {

DerivedTimestep derive_timestep(const TimestepInputs& in, const Particles& grains) {
  DerivedTimestep d;
  const std::string& file = in.file;
  if (grains.size() == 0) {
    // bodies on planes that stop them (a lander on a rigid floor): nothing to derive from; the
    // planes take their stiffness from the bodies and the step (sim/floor_contact.hpp)
    if (!(in.dt > 0))
      throw InputError(file, "timestep.dt", "\"auto\"",
                       "a run without grains derives no time step: give dt in s (a body's "
                       "contact with a plane that stops it then lasts 50 steps by default)");
    d.k_n_given = in.k_n > 0;
    d.k_n = d.k_n_given ? in.k_n : 1.0;  // N/m, scaled to each body's floor stiffness
    d.dt_given = true;
    d.dt = in.dt;
    d.skin = in.skin;
    return d;
  }
  std::vector<double> r = grains.radius;
  std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
  d.median_radius = r[r.size() / 2];
  // bed grains: all but large intruders (> 4 median radii), as the neighbour list classifies them
  double mass_sum = 0, min_mass = 1e300, min_r = 1e300, volume = 0, rho_sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < grains.size(); ++i) {
    if (grains.radius[i] > 4 * d.median_radius) continue;
    mass_sum += grains.mass[i];
    min_mass = std::min(min_mass, grains.mass[i]);
    min_r = std::min(min_r, grains.radius[i]);
    const double v = 4.0 / 3.0 * kPi * std::pow(grains.radius[i], 3);
    volume += v;
    rho_sum += grains.mass[i];
    ++count;
  }
  d.typical_mass = mass_sum / count;
  d.smallest_radius = min_r;
  const double x_max = in.overlap_max * min_r;
  const double g = in.gravity;
  const double rho = rho_sum / volume;
  const double size = 2.0 * std::cbrt(volume / count * 3.0 / (4.0 * kPi));  // mean diameter
  d.bed_height = in.bed_height;
  if (d.bed_height == 0 && in.bed_area > 0)
    d.bed_height = volume / (in.packing_fraction * in.bed_area);
  const double phi = in.packing_fraction;
  if (in.v_max > 0) d.k_n_kinetic = d.typical_mass * std::pow(in.v_max / x_max, 2);
  if (g > 0 && d.bed_height > 0)
    d.k_n_overburden = phi * rho * g * d.bed_height * size * size / x_max;

  d.k_n_given = in.k_n > 0;
  d.k_n = d.k_n_given ? in.k_n : std::max(d.k_n_kinetic, d.k_n_overburden);
  if (d.k_n <= 0)
    throw InputError(file, "contact.k_n", "\"auto\"",
                     "cannot derive k_n: give timestep.v_max (Eq. 1.13) or gravity with a bed "
                     "(Eq. 1.14), or set contact.k_n in N/m");

  d.shortest_contact = kPi * std::sqrt(0.5 * min_mass / d.k_n);
  if (in.normal == NormalModel::kHertz) {
    // A Hertz contact is shortest at the fastest impact: t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5)
    // (Johnson 1985, Contact Mechanics, Sec. 11.4), for two of the lightest, smallest grains at
    // the stiffest pair's E*.
    if (!(in.v_max > 0))
      throw InputError(file, "timestep.v_max", "0",
                       "normal = \"hertz\" needs the largest impact speed (m/s) to derive dt");
    double e_star = 0;
    for (const Material& a : in.materials)
      for (const Material& b : in.materials)
        if (a.youngs_modulus > 0 && b.youngs_modulus > 0)
          e_star =
              std::max(e_star, 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                                      (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus));
    const double m_star = 0.5 * min_mass, r_star = 0.5 * min_r;
    d.shortest_contact =
        2.868 * std::pow(m_star * m_star / (r_star * e_star * e_star * in.v_max), 0.2);
  }
  d.dt_given = in.dt > 0;
  d.dt = d.dt_given ? in.dt : d.shortest_contact / in.steps_per_contact;
  d.steps_per_contact = d.shortest_contact / d.dt;
  if (d.steps_per_contact < in.min_steps_per_contact) {
    std::ostringstream m;
    m << "the time step resolves the shortest contact (" << d.shortest_contact
      << " s, two of the lightest grains at k_n = " << d.k_n << " N/m) with only "
      << d.steps_per_contact << " steps; at least " << in.min_steps_per_contact
      << " are needed (30 recommended): use dt <= " << d.shortest_contact / 30 << " s";
    std::ostringstream v;
    v << d.dt;
    throw InputError(file, "timestep.dt", v.str(), m.str());
  }
  if (in.v_max > 0) d.expected_overlap_kinetic = in.v_max * std::sqrt(d.typical_mass / d.k_n);
  if (d.k_n_overburden > 0)
    d.expected_overlap_overburden = phi * rho * g * d.bed_height * size * size / d.k_n;
  d.skin = in.skin > 0 ? in.skin : 0.2 * d.median_radius;
  d.design_speed =
      in.normal == NormalModel::kHertz ? in.v_max : x_max * std::sqrt(d.k_n / d.typical_mass);
  return d;
}

std::string describe(const DerivedTimestep& d, const TimestepInputs& in, double k_t_over_k_n,
                     double duration) {
  std::ostringstream o;
  if (d.typical_mass == 0) {  // no grains (derive_timestep)
    o << "no grains: the bodies' contacts with planes that stop them only\n";
    o << "dt                     = " << d.dt << " s (given)\n";
    o << "steps for the run      = " << std::llround(duration / d.dt) << "\n";
    return o.str();
  }
  o << "k_n                    = " << d.k_n << " N/m" << (d.k_n_given ? " (given)" : " (derived)")
    << "\n";
  if (d.k_n_kinetic > 0)
    o << "  Eq. 1.13 (kinetic)   = " << d.k_n_kinetic << " N/m, v_max = " << in.v_max << " m/s\n";
  if (d.k_n_overburden > 0)
    o << "  Eq. 1.14 (overburden)= " << d.k_n_overburden << " N/m, H = " << d.bed_height << " m\n";
  o << "k_t                    = " << d.k_n * k_t_over_k_n << " N/m\n";
  o << "typical grain mass     = " << d.typical_mass << " kg\n";
  o << "smallest radius        = " << d.smallest_radius << " m\n";
  o << "shortest contact       = " << d.shortest_contact << " s\n";
  o << "dt                     = " << d.dt << " s" << (d.dt_given ? " (given)" : " (derived)")
    << "\n";
  o << "steps per contact      = " << d.steps_per_contact << "\n";
  if (d.expected_overlap_kinetic > 0)
    o << "expected max overlap   = " << d.expected_overlap_kinetic
      << " m = " << 100 * d.expected_overlap_kinetic / d.smallest_radius
      << "% of the smallest radius (impacts at v_max)\n";
  if (d.expected_overlap_overburden > 0)
    o << "expected static overlap= " << d.expected_overlap_overburden
      << " m = " << 100 * d.expected_overlap_overburden / d.smallest_radius
      << "% of the smallest radius (bed bottom)\n";
  o << "neighbour skin         = " << d.skin << " m\n";
  o << "steps for the run      = " << std::llround(duration / d.dt) << "\n";
  return o.str();
}

}  // namespace regolith
