#include "granular/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "granular/pair_geometry.hpp"

namespace regolith {

void PairList::serialize(StateArchive& ar) {
  ar.field("row_start", row_start, "1");  // (n+1) offsets into partner
  ar.field("partner", partner, "1");      // grain slot
  history.serialize(ar);
  ar.field("reference_position", reference_position, "m");
  if (!ar.reading()) return;
  bool csr = row_start.empty() ? partner.empty()
                               : row_start.front() == 0 && row_start.back() == partner.size() &&
                                     std::is_sorted(row_start.begin(), row_start.end());
  const std::size_t n = row_start.empty() ? 0 : row_start.size() - 1;
  for (std::uint32_t j : partner) csr = csr && j < n;
  if (!csr || history.size() != partner.size())
    ar.fail("row_start, partner and history are no CSR list");
  if (!reference_position.empty() && reference_position.size() + 1 != row_start.size())
    ar.fail("reference_position and row_start do not have one row per grain");
}

void NeighbourList::configure(const std::vector<double>& radius, double skin, double large_factor) {
  skin_ = skin;
  const std::size_t n = radius.size();
  large_.assign(n, 0);
  large_slots_.clear();
  grid_radius_ = 0;
  if (n == 0) return;
  std::vector<double> sorted = radius;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double limit = large_factor * sorted[n / 2];
  for (std::size_t i = 0; i < n; ++i) {
    if (radius[i] > limit) {
      large_[i] = 1;
      large_slots_.push_back(static_cast<std::uint32_t>(i));
    } else {
      grid_radius_ = std::max(grid_radius_, radius[i]);
    }
  }
}

double NeighbourList::max_displacement(const Particles& p) const {
  if (reference_position.size() != p.size()) return std::numeric_limits<double>::infinity();
  double d2 = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    d2 = std::max(d2, (p.position[i] - reference_position[i]).squaredNorm());
  return std::sqrt(d2);
}

namespace {

struct Grid {
  Vec3 lo;
  Vec3 cell;  // m, per axis: a periodic axis has a whole number of cells across its length
  int n[3];
  std::array<bool, 3> periodic{false, false, false};
  // The grid of the grid grains at positions x: cells of at least 2 r_grid + skin, coarsened if
  // a stray grain would make too many of them; along a periodic axis the box's length cut into
  // whole cells (positions are wrapped into the box at each rebuild). A function of the
  // positions alone, so a restored list gets the grid of its rebuild back from
  // reference_position.
  static Grid of(const std::vector<Vec3>& x, const std::vector<std::uint8_t>& large,
                 double cell_size, const PeriodicBox& box) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    std::size_t n_grid = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (large[i]) continue;
      lo = lo.cwiseMin(x[i]);
      hi = hi.cwiseMax(x[i]);
      ++n_grid;
    }
    Grid g;
    g.periodic = box.periodic;
    if (n_grid == 0) {
      lo.setZero();
      hi.setZero();
    }
    for (int a = 0; a < 3; ++a)
      if (box.periodic[a]) {
        lo[a] = box.lo[a];
        hi[a] = box.hi[a];
      }
    g.lo = lo;
    const double max_cells = 8.0 * static_cast<double>(n_grid) + 1000.0;
    double size = cell_size > 0 ? cell_size : 1.0;  // m (no grains: any size will do)
    for (;;) {
      double cells = 1;
      for (int a = 0; a < 3; ++a) {
        const double ext = hi[a] - lo[a];
        if (box.periodic[a]) {
          g.n[a] = std::max(1, static_cast<int>(std::floor(ext / size)));
          g.cell[a] = ext / g.n[a];
        } else {
          g.cell[a] = size;
          g.n[a] = static_cast<int>(ext / size) + 1;
        }
        cells *= g.n[a];
      }
      if (cells <= max_cells) break;
      size *= 1.5;
    }
    return g;
  }
  // the cell coordinate of x along an axis, not clamped
  int raw(const Vec3& x, int a) const {
    return static_cast<int>(std::floor((x[a] - lo[a]) / cell[a]));
  }
  int index(const Vec3& x, int& cx, int& cy, int& cz) const {
    cx = std::clamp(raw(x, 0), 0, n[0] - 1);
    cy = std::clamp(raw(x, 1), 0, n[1] - 1);
    cz = std::clamp(raw(x, 2), 0, n[2] - 1);
    return (cz * n[1] + cy) * n[0] + cx;
  }
  // The distinct cells of coordinates c0 .. c1 along axis a, into out:
  // clipped to the grid along an open axis, wrapped along a periodic one, each once.
  void cells(int a, int c0, int c1, std::vector<int>& out) const {
    out.clear();
    if (!periodic[a]) {
      for (int c = std::max(c0, 0); c <= std::min(c1, n[a] - 1); ++c) out.push_back(c);
    } else if (c1 - c0 + 1 >= n[a]) {
      for (int c = 0; c < n[a]; ++c) out.push_back(c);
    } else {
      for (int c = c0; c <= c1; ++c) out.push_back(((c % n[a]) + n[a]) % n[a]);
    }
  }
  // Slabs along axis a: one per cell, except along a periodic axis, where the first and last
  // cells are neighbours: there ⌊n/3⌋ 3 slabs of one or more whole cells each (so the three
  // colours alternate around the period too), or a single slab below 3 cells.
  int slab_count(int a) const {
    if (!periodic[a]) return n[a];
    return n[a] < 3 ? 1 : 3 * (n[a] / 3);
  }
  int slab_of_cell(int a, int c) const {
    const int s = slab_count(a);
    return s == n[a] ? c : static_cast<int>(static_cast<long>(c) * s / n[a]);
  }
  int longest_axis() const { return (n[0] >= n[1] && n[0] >= n[2]) ? 0 : (n[1] >= n[2] ? 1 : 2); }
};

}  // namespace

void NeighbourList::set_box(const PeriodicBox& box) {
  box_ = box;
  space_ = PairSpace(box);
}

void NeighbourList::rebuild(const Particles& p, int threads) {
  const std::size_t n = p.size();
  if (large_.size() != n) configure(p.radius, skin_);
  ++rebuilds;

  // --- bin grid grains into cells (counting sort) ---
  const Grid g = Grid::of(p.position, large_, 2.0 * grid_radius_ + skin_, box_);
  const std::size_t n_grid = n - large_slots_.size();
  const std::size_t n_cells = static_cast<std::size_t>(g.n[0]) * g.n[1] * g.n[2];
  cell_start_.assign(n_cells + 1, 0);
  grain_cell_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (large_[i]) continue;
    int cx, cy, cz;
    grain_cell_[i] = static_cast<std::uint32_t>(g.index(p.position[i], cx, cy, cz));
    ++cell_start_[grain_cell_[i] + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_grains_.resize(n_grid);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (!large_[i]) cell_grains_[fill[grain_cell_[i]]++] = static_cast<std::uint32_t>(i);
  }

  // --- build rows: owners are split in contiguous chunks, one per thread ---
  const int nt = std::max(1, threads);
  std::vector<std::vector<std::uint32_t>> part(nt);
  std::vector<std::uint32_t> count(n, 0);
  const double skin = skin_;
  const double reach_pad = grid_radius_ + skin;

#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const std::size_t i0 = n * t / nt, i1 = n * (t + 1) / nt;
    std::vector<std::uint32_t>& out = part[t];
    out.clear();
    std::vector<int> axis_cells[3];
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t row_begin = out.size();
      const Vec3 xi = p.position[i];
      const double ri = p.radius[i];
      // the cells to scan along each axis, each once (a periodic axis wraps)
      const bool is_large = large_[i] != 0;
      const bool fixed_i = p.fixed(i);  // two fixed grains never meet
      for (int a = 0; a < 3; ++a) {
        if (!is_large) {
          const int c = std::clamp(g.raw(xi, a), 0, g.n[a] - 1);
          g.cells(a, c - 1, c + 1, axis_cells[a]);
        } else {  // a large grain owns all its pairs: grid grains within reach, and larger-slot
                  // large grains
          const double reach = ri + reach_pad;
          g.cells(a, g.raw(xi, a) - static_cast<int>(std::ceil(reach / g.cell[a])),
                  g.raw(xi, a) + static_cast<int>(std::ceil(reach / g.cell[a])), axis_cells[a]);
        }
      }
      auto scan = [&](int x, int y, int z) {
        const std::size_t c = (static_cast<std::size_t>(z) * g.n[1] + y) * g.n[0] + x;
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const std::uint32_t j = cell_grains_[k];
          if ((!is_large && j <= i) || (fixed_i && p.fixed(j))) continue;
          const double cut = ri + p.radius[j] + skin;
          if (space_.displacement(xi, p.position[j]).squaredNorm() < cut * cut) out.push_back(j);
        }
      };
      for (int z : axis_cells[2])
        for (int y : axis_cells[1])
          for (int x : axis_cells[0]) scan(x, y, z);
      if (is_large)
        for (std::uint32_t j : large_slots_) {
          if (j <= i || (fixed_i && p.fixed(j))) continue;
          const double cut = ri + p.radius[j] + skin;
          if (space_.displacement(xi, p.position[j]).squaredNorm() < cut * cut) out.push_back(j);
        }
      std::sort(out.begin() + row_begin, out.end());
      count[i] = static_cast<std::uint32_t>(out.size() - row_begin);
    }
  }

  std::vector<std::uint32_t> new_start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) new_start[i + 1] = new_start[i] + count[i];
  std::vector<std::uint32_t> new_partner(new_start[n]);
  {
    std::size_t off = 0;
    for (int t = 0; t < nt; ++t) {
      std::copy(part[t].begin(), part[t].end(), new_partner.begin() + off);
      off += part[t].size();
    }
  }

  // --- carry history: merge old and new rows (both sorted by partner) ---
  HistoryStore new_history(history.layout());
  new_history.resize(new_partner.size());
  const bool have_old = row_start.size() == n + 1;
  if (have_old) {
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t a = row_start[i];
      const std::uint32_t a_end = row_start[i + 1];
      for (std::uint32_t b = new_start[i]; b < new_start[i + 1] && a < a_end; ++b) {
        while (a < a_end && partner[a] < new_partner[b]) ++a;
        if (a < a_end && partner[a] == new_partner[b]) new_history.copy(b, history, a);
      }
    }
  }
  row_start.swap(new_start);
  partner.swap(new_partner);
  history = std::move(new_history);
  reference_position = p.position;
  assign_slabs();
}

void NeighbourList::assign_slabs() {
  const std::size_t n = reference_position.size();
  if (large_.size() != n) return;  // not configured for these grains: no rows to split
  const Grid g = Grid::of(reference_position, large_, 2.0 * grid_radius_ + skin_, box_);
  // slabs across the longest side, so that there are as many as possible
  const int axis = g.longest_axis();
  const int n_slabs = g.slab_count(axis);
  slab_of_.assign(n, 0);
  slab_start.assign(std::size_t(n_slabs) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (large_[i]) continue;
    int c[3];
    g.index(reference_position[i], c[0], c[1], c[2]);
    slab_of_[i] = std::uint32_t(g.slab_of_cell(axis, c[axis]));
    ++slab_start[slab_of_[i] + 1];
  }
  for (int s = 0; s < n_slabs; ++s) slab_start[s + 1] += slab_start[s];
  slab_rows.resize(slab_start.back());
  std::vector<std::uint32_t> fill(slab_start.begin(), slab_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    if (!large_[i]) slab_rows[fill[slab_of_[i]]++] = std::uint32_t(i);
}

}  // namespace regolith

namespace regolith {

namespace {

// Spreads the low 21 bits of x so that one zero bit separates each (2-D Morton interleave).
std::uint64_t spread2(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 16) & 0x0000ffff0000ffffULL;
  x = (x | x << 8) & 0x00ff00ff00ff00ffULL;
  x = (x | x << 4) & 0x0f0f0f0f0f0f0f0fULL;
  x = (x | x << 2) & 0x3333333333333333ULL;
  x = (x | x << 1) & 0x5555555555555555ULL;
  return x;
}

// Cell index c = x / cell along one axis, clamped to the 21 bits of a Morton coordinate.
std::uint64_t morton_cell(double x, double cell) {
  return std::uint64_t(std::clamp(std::floor(x / cell), 0.0, double(0x1fffff)));
}

}  // namespace

std::vector<std::uint32_t> NeighbourList::spatial_order(const std::vector<Vec3>& x) const {
  const std::size_t n = x.size();
  std::vector<std::uint32_t> perm(n);
  for (std::size_t i = 0; i < n; ++i) perm[i] = std::uint32_t(i);
  if (n == 0 || large_.size() != n) return perm;
  // The slabs assign_slabs cuts from these positions: one grid cell (2 r_grid + skin, or
  // coarser) thick across the longest side. Across a slab, cells of 2 r_grid (a grain's width).
  const Grid g = Grid::of(x, large_, 2.0 * grid_radius_ + skin_, box_);
  const int axis = g.longest_axis();
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double cell = grid_radius_ > 0 ? 2.0 * grid_radius_ : g.cell.minCoeff();
  // (key, old slot): the slot breaks ties, so the order is stable
  std::vector<std::pair<std::uint64_t, std::uint32_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    int c[3];
    g.index(x[i], c[0], c[1], c[2]);
    const Vec3 d = x[i] - g.lo;
    key[i] = {std::uint64_t(c[axis]) << 42 | spread2(morton_cell(d[u], cell)) |
                  spread2(morton_cell(d[v], cell)) << 1,
              std::uint32_t(i)};
  }
  std::sort(key.begin(), key.end());
  for (std::size_t k = 0; k < n; ++k) perm[k] = key[k].second;
  return perm;
}

void NeighbourList::permute(const std::vector<std::uint32_t>& perm) {
  const std::size_t n = perm.size();
  std::vector<std::uint32_t> slot(n);  // the new slot of each old slot
  for (std::size_t k = 0; k < n; ++k) slot[perm[k]] = std::uint32_t(k);
  if (reference_position.size() == n) Particles::permute_arrays(perm, reference_position);
  if (large_.size() == n) {
    Particles::permute_arrays(perm, large_);
    large_slots_.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (large_[i]) large_slots_.push_back(std::uint32_t(i));
  }
  if (row_start.size() == n + 1) {
    // the owner of a pair under the new slots: the large grain of a mixed pair, else the smaller
    const bool have_large = large_.size() == n;
    auto a_owns = [&](std::uint32_t a, std::uint32_t b) {
      if (have_large && large_[a] != large_[b]) return large_[a] != 0;
      return a < b;
    };
    const std::size_t pairs = partner.size();
    const int t_at = history.layout().tangential;  // offset of the tangential spring, or -1
    const std::size_t stride = std::size_t(history.layout().stride);
    std::vector<double> kept(stride);
    std::vector<std::uint32_t> start(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
        const std::uint32_t a = slot[i], b = slot[partner[k]];
        ++start[(a_owns(a, b) ? a : b) + 1];
      }
    for (std::size_t r = 0; r < n; ++r) start[r + 1] += start[r];
    // source[q]: the old index of the entry that goes to new index q
    std::vector<std::uint32_t> source(pairs), next_partner(pairs);
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
          const std::uint32_t a = slot[i], b = slot[partner[k]];
          const bool keep = a_owns(a, b);
          if (!keep && t_at >= 0) {            // seen from the other grain (see the header)
            double* e = history.at(k) + t_at;  // (a contact not begun keeps a zero spring)
            if (e[0] != 0 || e[1] != 0 || e[2] != 0)
              for (int c = 0; c < 3; ++c) e[c] = -e[c];
          }
          const std::uint32_t q = fill[keep ? a : b]++;
          source[q] = k;
          next_partner[q] = keep ? b : a;
        }
    }
    // each row by partner (rows are short: insertion sort)
    for (std::size_t r = 0; r < n; ++r)
      for (std::uint32_t q = start[r] + 1; q < start[r + 1]; ++q)
        for (std::uint32_t t = q; t > start[r] && next_partner[t - 1] > next_partner[t]; --t) {
          std::swap(next_partner[t - 1], next_partner[t]);
          std::swap(source[t - 1], source[t]);
        }
    // history[q] = old history[source[q]], in place along each cycle of the permutation
    for (std::size_t first = 0; first < pairs; ++first) {
      if (source[first] == first) continue;  // in place, or its cycle is done
      std::copy_n(history.at(first), stride, kept.data());
      std::size_t q = first;
      for (;;) {
        const std::size_t from = source[q];
        source[q] = std::uint32_t(q);
        if (from == first) {
          std::copy_n(kept.data(), stride, history.at(q));
          break;
        }
        std::copy_n(history.at(from), stride, history.at(q));
        q = from;
      }
    }
    row_start.swap(start);
    partner.swap(next_partner);
  }
  assign_slabs();
}

std::vector<std::uint32_t> sort_spatially(Particles& p, double skin,
                                          std::vector<std::uint32_t>& row_start,
                                          std::vector<std::uint32_t>& partner,
                                          HistoryStore& history) {
  NeighbourList nl;
  nl.configure(p.radius, skin);
  const std::vector<std::uint32_t> perm = nl.spatial_order(p.position);
  p.permute(perm);
  nl.row_start.swap(row_start);
  nl.partner.swap(partner);
  std::swap(nl.history, history);  // (in its own layout: NeighbourList::permute reads it)
  nl.permute(perm);
  nl.row_start.swap(row_start);
  nl.partner.swap(partner);
  std::swap(nl.history, history);
  return perm;
}

}  // namespace regolith
