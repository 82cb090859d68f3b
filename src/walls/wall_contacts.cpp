#include "walls/wall_contacts.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace regolith {

namespace {

// Sizes `to` for the grains `to_grain` and copies the entries of grains also in `from_grain`
// (both ascending): a rebuilt list keeps the history of the contacts that persist.
template <class T>
void carry_by_grain(const std::vector<std::uint32_t>& from_grain, const std::vector<T>& from,
                    const std::vector<std::uint32_t>& to_grain, std::vector<T>& to) {
  to.assign(to_grain.size(), T{});
  std::size_t a = 0;
  for (std::size_t b = 0; b < to_grain.size() && a < from_grain.size(); ++b) {
    while (a < from_grain.size() && from_grain[a] < to_grain[b]) ++a;
    if (a < from_grain.size() && from_grain[a] == to_grain[b]) to[b] = from[a];
  }
}

}  // namespace

void rebuild_wall_lists(const Particles& p, const std::vector<Wall>& walls, double skin,
                        std::vector<WallContactList>& lists, int threads) {
  lists.resize(walls.size());
  const std::size_t n = p.size();
  const int nt = std::max(1, threads);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    if (wall.shape == WallShape::kMesh) {
      lists[w] = {};
      continue;
    }
    std::vector<std::vector<std::uint32_t>> part(nt);
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num();
      const std::size_t team = std::size_t(omp_get_num_threads());
      const std::size_t i0 = n * t / team, i1 = n * (t + 1) / team;
      for (std::size_t i = i0; i < i1; ++i)
        if (wall.closest(p.position[i]).distance < p.radius[i] + skin)
          part[t].push_back(static_cast<std::uint32_t>(i));
    }
    WallContactList fresh;
    for (auto& v : part) fresh.grain.insert(fresh.grain.end(), v.begin(), v.end());
    carry_by_grain(lists[w].grain, lists[w].history, fresh.grain, fresh.history);
    lists[w] = std::move(fresh);
  }
}

void rebuild_group_lists(const std::vector<WallGroup>& groups,
                         std::vector<WallContactList>& wall_lists,
                         std::vector<GroupContactList>& lists) {
  lists.resize(groups.size());
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const std::vector<std::uint32_t>& members = groups[gi].walls;
    // merge the members' lists (each ascending by grain): a grain with its members, ascending
    std::vector<std::size_t> at(members.size(), 0);
    GroupContactList fresh;
    fresh.member_start.push_back(0);
    for (;;) {
      std::uint32_t next = UINT32_MAX;
      for (std::size_t m = 0; m < members.size(); ++m) {
        const auto& grains = wall_lists[members[m]].grain;
        if (at[m] < grains.size()) next = std::min(next, grains[at[m]]);
      }
      if (next == UINT32_MAX) break;
      for (std::size_t m = 0; m < members.size(); ++m) {
        const auto& grains = wall_lists[members[m]].grain;
        if (at[m] < grains.size() && grains[at[m]] == next) {
          fresh.member.push_back(std::uint16_t(m));
          ++at[m];
        }
      }
      fresh.grain.push_back(next);
      fresh.member_start.push_back(std::uint32_t(fresh.member.size()));
    }
    carry_by_grain(lists[gi].grain, lists[gi].slots, fresh.grain, fresh.slots);
    lists[gi] = std::move(fresh);
    for (std::uint32_t w : members) wall_lists[w] = {};
  }
}

void rebuild_mesh_lists(const Particles& p, const std::vector<Wall>& walls, double skin,
                        std::vector<MeshContactList>& lists, int threads) {
  lists.resize(walls.size());
  const std::size_t n = p.size();
  const int nt = std::max(1, threads);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    if (wall.shape != WallShape::kMesh) {
      lists[w] = {};
      continue;
    }
    const MeshGeometry& g = *wall.mesh;
    struct Part {
      std::vector<std::uint32_t> grain, count, cand;
    };
    std::vector<Part> part(nt);
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num();
      const std::size_t team = std::size_t(omp_get_num_threads());
      Part& mine = part[t];
      const std::size_t i0 = n * t / team, i1 = n * (t + 1) / team;
      for (std::size_t i = i0; i < i1; ++i) {
        const Vec3 local = wall.frame.transpose() * (p.position[i] - wall.origin);
        const std::size_t before = mine.cand.size();
        mesh_candidates(g, local, p.radius[i] + skin, mine.cand);
        if (mine.cand.size() == before) continue;
        mine.grain.push_back(std::uint32_t(i));
        mine.count.push_back(std::uint32_t(mine.cand.size() - before));
      }
    }
    MeshContactList fresh;
    fresh.cand_start.push_back(0);
    for (const Part& q : part) {
      fresh.grain.insert(fresh.grain.end(), q.grain.begin(), q.grain.end());
      fresh.cand.insert(fresh.cand.end(), q.cand.begin(), q.cand.end());
      for (std::uint32_t c : q.count) fresh.cand_start.push_back(fresh.cand_start.back() + c);
    }
    carry_by_grain(lists[w].grain, lists[w].slots, fresh.grain, fresh.slots);
    lists[w] = std::move(fresh);
  }
}

namespace {

// The entries of a list under new slots: their grains renamed, and the order that sorts them.
std::vector<std::uint32_t> renamed_order(const std::vector<std::uint32_t>& slot,
                                         std::vector<std::uint32_t>& grain) {
  for (std::uint32_t& g : grain) g = slot[g];
  std::vector<std::uint32_t> order(grain.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = std::uint32_t(k);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return grain[a] < grain[b]; });
  return order;
}

template <class T>
void gather(const std::vector<std::uint32_t>& order, std::vector<T>& a) {
  std::vector<T> out;
  out.reserve(a.size());
  for (std::uint32_t k : order) out.push_back(a[k]);
  a.swap(out);
}

// A CSR (start, items) with its rows gathered in `order`.
template <class T>
void gather_rows(const std::vector<std::uint32_t>& order, std::vector<std::uint32_t>& start,
                 std::vector<T>& items) {
  std::vector<std::uint32_t> s{0};
  std::vector<T> out;
  out.reserve(items.size());
  for (std::uint32_t k : order) {
    out.insert(out.end(), items.begin() + start[k], items.begin() + start[k + 1]);
    s.push_back(std::uint32_t(out.size()));
  }
  start.swap(s);
  items.swap(out);
}

}  // namespace

void permute_candidate_lists(const std::vector<std::uint32_t>& slot,
                             std::vector<WallContactList>& walls,
                             std::vector<MeshContactList>& meshes,
                             std::vector<GroupContactList>& groups) {
  for (WallContactList& l : walls) {
    if (l.grain.empty()) continue;
    const std::vector<std::uint32_t> order = renamed_order(slot, l.grain);
    gather(order, l.grain);
    gather(order, l.history);
  }
  for (MeshContactList& l : meshes) {
    if (l.grain.empty()) continue;  // (an empty list may have no CSR start either)
    const std::vector<std::uint32_t> order = renamed_order(slot, l.grain);
    gather(order, l.grain);
    gather_rows(order, l.cand_start, l.cand);
    gather(order, l.slots);
  }
  for (GroupContactList& l : groups) {
    if (l.grain.empty()) continue;  // (an empty list may have no CSR start either)
    const std::vector<std::uint32_t> order = renamed_order(slot, l.grain);
    gather(order, l.grain);
    gather_rows(order, l.member_start, l.member);
    gather(order, l.slots);
  }
}

}  // namespace regolith
