#include "sim/contact_energy.hpp"

#include <cmath>
#include <limits>

#include "sim/simulation.hpp"

namespace regolith {

double grain_contact_elastic_energy(const Simulation& sim) {
  const std::vector<PairParams>& table = sim.pair_table();
  for (const PairParams& pp : table) {
    const ContactModelChoice& m = pp.models;
    if (m.normal != NormalModel::kHooke || m.tangential == TangentialModel::kMindlin ||
        m.twisting == TwistingModel::kSds || m.cohesion != CohesionModel::kNone)
      return std::numeric_limits<double>::quiet_NaN();
  }
  const Particles& p = sim.grains;
  const NeighbourList& list = sim.neighbours();
  const HistoryLayout& layout = list.history.layout();
  const std::size_t n_materials = sim.material_count();
  const std::size_t n = list.row_start.empty() ? 0 : list.row_start.size() - 1;
  double energy = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      const PairParams& pp = table[p.material[i] * n_materials + p.material[j]];
      const double x = p.radius[i] + p.radius[j] -
                       list.space().displacement(p.position[i], p.position[j]).norm();
      if (x > 0) energy += 0.5 * pp.k_n * x * x;
      const double* entry = list.history.at(k);
      if (!history_begun(layout, entry)) continue;
      if (layout.tangential >= 0 && pp.models.tangential == TangentialModel::kLinearHistory) {
        const double* s = entry + layout.tangential;
        energy += 0.5 * pp.k_t * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
      }
      if (layout.rolling >= 0 && pp.models.rolling == RollingModel::kSds) {
        const double* s = entry + layout.rolling;
        energy += 0.5 * pp.k_r * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
      }
    }
  return energy;
}

}  // namespace regolith
