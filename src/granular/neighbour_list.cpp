#include "granular/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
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
  double cell;
  int nx, ny, nz;
  // The grid of the grid grains at positions x: cells of 2 r_grid + skin, coarsened if a stray
  // grain would make too many of them. A function of the positions alone, so a restored list
  // gets the grid of its rebuild back from reference_position.
  static Grid of(const std::vector<Vec3>& x, const std::vector<std::uint8_t>& large,
                 double cell_size) {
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
    g.cell = cell_size;
    if (n_grid == 0) {
      lo.setZero();
      hi.setZero();
    }
    g.lo = lo;
    const double max_cells = 8.0 * static_cast<double>(n_grid) + 1000.0;
    for (;;) {
      const Vec3 ext = (hi - lo) / g.cell;
      const double cells =
          (std::floor(ext.x()) + 1) * (std::floor(ext.y()) + 1) * (std::floor(ext.z()) + 1);
      if (cells <= max_cells) break;
      g.cell *= 1.5;
    }
    g.nx = static_cast<int>((hi.x() - lo.x()) / g.cell) + 1;
    g.ny = static_cast<int>((hi.y() - lo.y()) / g.cell) + 1;
    g.nz = static_cast<int>((hi.z() - lo.z()) / g.cell) + 1;
    return g;
  }
  int index(const Vec3& x, int& cx, int& cy, int& cz) const {
    cx = std::clamp(static_cast<int>((x.x() - lo.x()) / cell), 0, nx - 1);
    cy = std::clamp(static_cast<int>((x.y() - lo.y()) / cell), 0, ny - 1);
    cz = std::clamp(static_cast<int>((x.z() - lo.z()) / cell), 0, nz - 1);
    return (cz * ny + cy) * nx + cx;
  }
};

}  // namespace

void NeighbourList::rebuild(const Particles& p, int threads) {
  const std::size_t n = p.size();
  if (large_.size() != n) configure(p.radius, skin_);
  ++rebuilds;

  // --- bin grid grains into cells (counting sort) ---
  const Grid g = Grid::of(p.position, large_, 2.0 * grid_radius_ + skin_);
  const std::size_t n_grid = n - large_slots_.size();
  const std::size_t n_cells = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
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
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t row_begin = out.size();
      const Vec3 xi = p.position[i];
      const double ri = p.radius[i];
      if (!large_[i]) {
        int cx, cy, cz;
        g.index(xi, cx, cy, cz);
        for (int dz = -1; dz <= 1; ++dz) {
          const int z = cz + dz;
          if (z < 0 || z >= g.nz) continue;
          for (int dy = -1; dy <= 1; ++dy) {
            const int y = cy + dy;
            if (y < 0 || y >= g.ny) continue;
            for (int dx = -1; dx <= 1; ++dx) {
              const int x = cx + dx;
              if (x < 0 || x >= g.nx) continue;
              const std::size_t c = (static_cast<std::size_t>(z) * g.ny + y) * g.nx + x;
              for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
                const std::uint32_t j = cell_grains_[k];
                if (j <= i) continue;
                const double cut = ri + p.radius[j] + skin;
                if (PairSpace::displacement(xi, p.position[j]).squaredNorm() < cut * cut)
                  out.push_back(j);
              }
            }
          }
        }
      } else {
        // A large grain owns all its pairs: grid grains within reach, and larger-slot large grains.
        const double reach = ri + reach_pad;
        int x0, y0, z0, x1, y1, z1;
        g.index(xi - Vec3::Constant(reach), x0, y0, z0);
        g.index(xi + Vec3::Constant(reach), x1, y1, z1);
        for (int z = z0; z <= z1; ++z)
          for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
              const std::size_t c = (static_cast<std::size_t>(z) * g.ny + y) * g.nx + x;
              for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
                const std::uint32_t j = cell_grains_[k];
                const double cut = ri + p.radius[j] + skin;
                if (PairSpace::displacement(xi, p.position[j]).squaredNorm() < cut * cut)
                  out.push_back(j);
              }
            }
        for (std::uint32_t j : large_slots_) {
          if (j <= i) continue;
          const double cut = ri + p.radius[j] + skin;
          if (PairSpace::displacement(xi, p.position[j]).squaredNorm() < cut * cut)
            out.push_back(j);
        }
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
  const Grid g = Grid::of(reference_position, large_, 2.0 * grid_radius_ + skin_);
  // slabs across the longest side, so that there are as many as possible
  const int axis = (g.nx >= g.ny && g.nx >= g.nz) ? 0 : (g.ny >= g.nz ? 1 : 2);
  const int n_slabs = axis == 0 ? g.nx : (axis == 1 ? g.ny : g.nz);
  slab_of_.assign(n, 0);
  slab_start.assign(std::size_t(n_slabs) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (large_[i]) continue;
    int c[3];
    g.index(reference_position[i], c[0], c[1], c[2]);
    slab_of_[i] = std::uint32_t(c[axis]);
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

}  // namespace

std::vector<std::uint32_t> sort_spatially(Particles& p, double skin,
                                          std::vector<std::uint32_t>& row_start,
                                          std::vector<std::uint32_t>& partner,
                                          std::vector<ContactHistory>& history) {
  const std::size_t n = p.size();
  std::vector<std::uint32_t> perm(n);
  if (n == 0) return perm;
  // history by pair of ids, from the old rows
  std::map<std::pair<std::int64_t, std::int64_t>, ContactHistory> by_ids;
  if (row_start.size() == n + 1)
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
        const std::int64_t a = p.id[i], b = p.id[partner[k]];
        const ContactHistory& h = history[k];
        if (h.begun()) by_ids[{std::min(a, b), std::max(a, b)}] = h;
      }
  // Slab-major order: the slabs the neighbour list will cut (one cell of 2 r_grid + skin thick
  // across the longest side, neighbour_list.hpp), each along a 2-D Morton curve of cells of
  // 2 r_grid across it, so that the pair pass's threads, which walk the list slab by slab, read
  // memory in order.
  std::vector<double> sorted = p.radius;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double large = 4.0 * sorted[n / 2];  // as NeighbourList::configure's default
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  double r_grid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    lo = lo.cwiseMin(p.position[i]);
    hi = hi.cwiseMax(p.position[i]);
    if (p.radius[i] <= large) r_grid = std::max(r_grid, p.radius[i]);
  }
  const Vec3 ext = hi - lo;
  const int axis = (ext.x() >= ext.y() && ext.x() >= ext.z()) ? 0 : (ext.y() >= ext.z() ? 1 : 2);
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double slab = 2 * r_grid + skin, cell = 2 * r_grid;
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 c = p.position[i] - lo;
    key[i] = std::uint64_t(c[axis] / slab) << 42 | spread2(std::uint64_t(c[u] / cell)) |
             spread2(std::uint64_t(c[v] / cell)) << 1;
    perm[i] = static_cast<std::uint32_t>(i);
  }
  std::stable_sort(perm.begin(), perm.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  Particles q;
  q.reserve(n);
  for (std::uint32_t k : perm) {
    q.position.push_back(p.position[k]);
    q.velocity.push_back(p.velocity[k]);
    q.spin.push_back(p.spin[k]);
    q.force.push_back(p.force[k]);
    q.torque.push_back(p.torque[k]);
    q.radius.push_back(p.radius[k]);
    q.mass.push_back(p.mass[k]);
    q.inv_mass.push_back(p.inv_mass[k]);
    q.inv_inertia.push_back(p.inv_inertia[k]);
    q.material.push_back(p.material[k]);
    q.id.push_back(p.id[k]);
  }
  p = std::move(q);
  NeighbourList nl;
  nl.configure(p.radius, skin);
  nl.rebuild(p, 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const std::int64_t a = p.id[i], b = p.id[nl.partner[k]];
      auto it = by_ids.find({std::min(a, b), std::max(a, b)});
      if (it != by_ids.end()) nl.history.store(k, it->second);
    }
  row_start = std::move(nl.row_start);
  partner = std::move(nl.partner);
  history = nl.history.all();
  return perm;
}

}  // namespace regolith
