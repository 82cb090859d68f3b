// Verlet neighbour list on a cell grid, with the contact history stored beside each entry.
//
// Rows are owned: entry (i, j) sits in row i. Grid grains own their partners with a larger slot;
// large grains (radius above `large_factor` times the median, e.g. an impactor 30x the grain
// size) are kept out of the grid so the cell size stays that of the bed, and own every pair
// they take part in. Rows are sorted by partner, so history is carried across a rebuild by a
// merge of the old and the new row. Cost per rebuild is linear in the number of grains.
//
// Slabs, for threads without write conflicts: the grid's cells are cut into slabs one cell
// thick across the longest side of the bed (along a periodic side a multiple of three slabs of
// whole cells, so that the colours below also alternate across the periodic face). A grid grain's
// partners lie in the 27 cells about its own, so a row of slab s writes only grains of slabs s-1, s
// and s+1, and rows of slabs three apart never write the same grain. The pair pass runs the slabs
// in three colours (s mod 3), each colour's slabs side by side, and each slab's rows in slot order:
// every grain receives its forces in the same order whatever the number of threads, so results are
// bit-identical for any thread count, with no per-thread force buffers.
#pragma once

#include <cstdint>
#include <vector>

#include "contact_law.hpp"
#include "pair_geometry.hpp"
#include "particles.hpp"

namespace regolith {

// What a restart needs of the neighbour list, kept verbatim by checkpoints: CSR rows by owner
// grain with the contact history beside each entry, and the positions of the last rebuild.
struct PairList {
  std::vector<std::uint32_t> row_start;  // (n+1)
  std::vector<std::uint32_t> partner;    // (pairs)
  HistoryStore history;                  // (pairs), the quantities of the sub-models in use
  std::vector<Vec3> reference_position;  // (n,3) m, positions at the last rebuild

  // A checkpoint's /lists/pairs. Reading refuses rows that are no CSR over their partners.
  void serialize(StateArchive& ar);
};

class NeighbourList : public PairList {
 public:
  // Classifies grains (radii are constant over a run) and sets the skin (m).
  void configure(const std::vector<double>& radius, double skin, double large_factor = 4.0);

  // The space the grains live in (open unless set): periodic axes wrap the cell grid and give
  // the nearest image of each pair. Set before the first rebuild; grains must be wrapped into
  // the box before each (Simulation does it).
  void set_box(const PeriodicBox& box);
  const PeriodicBox& box() const { return box_; }
  const PairSpace& space() const { return space_; }

  // m, the largest grain displacement since the last rebuild (the step's kick_drift stage
  // computes it on the way; this is for a restored list).
  double max_displacement(const Particles& p) const;

  // Builds the list from the current positions, carrying history of surviving entries.
  void rebuild(const Particles& p, int threads);

  // Labels the grid grains by slab from the positions of the last rebuild (reference_position);
  // rebuild() does it, and a restored list calls it.
  void assign_slabs();

  // The grains' memory order for this list: slab by slab (the slabs assign_slabs cuts from
  // positions x), each slab along a 2-D Morton (Z-order) curve of cells 2 r_grid wide across it,
  // so that grains close in space are close in memory and each slab's rows are one stretch of
  // it, read in order by the pair pass. Returns perm: new slot k would hold old slot perm[k].
  // Ties keep their slot order, so sorted grains give the identity.
  std::vector<std::uint32_t> spatial_order(const std::vector<Vec3>& x) const;

  // The list follows the grains through a permutation (new slot k holds old slot perm[k]): the
  // reference positions and the large grains move with them; each entry keeps its history and
  // goes to the row of its owner under the new slots (the smaller slot, or the large grain),
  // rows sorted by partner as a rebuild leaves them. An entry whose owner changes sees the pair
  // from the other side: n and the relative velocity change sign, so its tangential spring does
  // too, while the rolling spring (from -R (w_i - w_j) x n), the twist angle (from
  // (w_i - w_j) . n) and the closing speed do not. The pairs are those of the last rebuild, so
  // the rebuild schedule is unchanged. Memory: 8 bytes a pair beside the list, no copy of the
  // history (it is permuted in place along the cycles of the permutation).
  void permute(const std::vector<std::uint32_t>& perm);

  std::size_t pair_count() const { return partner.size(); }
  std::size_t slab_count() const { return slab_start.empty() ? 0 : slab_start.size() - 1; }
  const std::vector<std::uint32_t>& large_slots() const { return large_slots_; }
  double skin() const { return skin_; }
  bool is_large(std::size_t i) const { return large_[i] != 0; }
  std::size_t large_count() const { return large_slots_.size(); }

  std::int64_t rebuilds = 0;
  // The rows of each slab: slab_rows[slab_start[s] .. slab_start[s+1]) are the grid grains of
  // slab s, ascending. Large grains are in large_slots() instead.
  std::vector<std::uint32_t> slab_start;  // (slabs + 1)
  std::vector<std::uint32_t> slab_rows;   // (grid grains)

 private:
  double skin_ = 0;
  PeriodicBox box_;
  PairSpace space_;
  double grid_radius_ = 0;           // m, largest radius of a grid grain
  std::vector<std::uint8_t> large_;  // (n) 1 for large grains
  std::vector<std::uint32_t> large_slots_;
  // scratch kept between rebuilds to avoid reallocations
  std::vector<std::uint32_t> cell_start_, cell_grains_, grain_cell_;
  std::vector<std::uint32_t> slab_of_;
};

}  // namespace regolith

namespace regolith {

// Reorders grains in the memory order of a neighbour list with this skin
// (NeighbourList::spatial_order), in place. `row_start`, `partner` and `history` (CSR by owner,
// as NeighbourList; empty if there is none) follow the grains (NeighbourList::permute). Returns
// the permutation: new slot k holds old slot perm[k].
std::vector<std::uint32_t> sort_spatially(Particles& p, double skin,
                                          std::vector<std::uint32_t>& row_start,
                                          std::vector<std::uint32_t>& partner,
                                          HistoryStore& history);
// The same for grains without a list.
inline std::vector<std::uint32_t> sort_spatially(Particles& p, double skin) {
  std::vector<std::uint32_t> row_start, partner;
  HistoryStore history;
  return sort_spatially(p, skin, row_start, partner, history);
}

}  // namespace regolith
