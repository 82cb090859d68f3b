// The grains' memory order during a run (Simulation::resort) and the slot -> id layer on top
// of it. Grains live in slots, the arrays of Particles; ids are what users see. A run re-sorts
// now and then because grains that mix (an impact, a shaken bed) lose the memory order the
// pair pass reads them in: on a 1e6-grain bed the pair pass is nearly all of a step, and most
// of it cache misses when partners lie far apart in memory.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "sim/simulation.hpp"

namespace regolith {

void Simulation::index_ids() {
  const std::size_t n = grains.size();
  id_order_.resize(n);
  for (std::size_t k = 0; k < n; ++k) id_order_[k] = std::uint32_t(k);
  const std::int64_t* id = grains.id.data();
  std::stable_sort(id_order_.begin(), id_order_.end(),
                   [id](std::uint32_t a, std::uint32_t b) { return id[a] < id[b]; });
}

std::size_t Simulation::slot_of(std::int64_t id) const {
  const std::int64_t* ids = grains.id.data();
  const auto it =
      std::lower_bound(id_order_.begin(), id_order_.end(), id,
                       [ids](std::uint32_t slot, std::int64_t x) { return ids[slot] < x; });
  if (it == id_order_.end() || ids[*it] != id)
    throw std::out_of_range("no grain has id " + std::to_string(id));
  return *it;
}

bool Simulation::resort() {
  const std::size_t n = grains.size();
  // the order of the list's last rebuild: its slabs' rows become one stretch of slots each
  if (neighbours_.reference_position.size() != n) return false;
  const std::vector<std::uint32_t> perm = neighbours_.spatial_order(neighbours_.reference_position);
  bool moved = false;
  for (std::size_t k = 0; k < n && !moved; ++k) moved = perm[k] != k;
  if (!moved) return false;
  std::vector<std::uint32_t> slot(n);  // the new slot of each old slot
  for (std::size_t k = 0; k < n; ++k) slot[perm[k]] = std::uint32_t(k);
  grains.permute(perm);
  neighbours_.permute(perm);
  permute_candidate_lists(slot, wall_lists_, mesh_lists_, group_lists_);
  // the last pass's records, as that pass would have left them under the new slots
  for (ContactRecord& r : contact_records_) r.grain = slot[r.grain];
  std::stable_sort(contact_records_.begin(), contact_records_.end(),
                   [](const ContactRecord& a, const ContactRecord& b) {
                     return a.wall != b.wall ? a.wall < b.wall : a.grain < b.grain;
                   });
  for (std::uint32_t& s : id_order_) s = slot[s];
  ++resorts_;
  return true;
}

}  // namespace regolith
