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
    MeshContactList& list = lists[w];
    // The new list is filled into the spare buffers and swapped in, so the old one's arrays
    // become the next rebuild's buffers: every array here is cleared, never freed, and grows
    // only past its largest size so far (no allocation per grain, nor per rebuild once the lists
    // have reached their size; MeshGrid.RebuildsAllocateNothingOnceGrown).
    MeshListBuffers& b = list.spare;
    if (b.part.size() < std::size_t(nt)) b.part.resize(std::size_t(nt));
    std::size_t team = 1;
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num();
#pragma omp single
      team = std::size_t(omp_get_num_threads());  // (the implied barrier publishes it)
      MeshListBuffers::Part& mine = b.part[t];
      mine.grain.clear();
      mine.count.clear();
      mine.cand.clear();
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
    // the threads' shares in thread order: grains ascending, whatever the thread count
    b.grain.clear();
    b.cand.clear();
    b.cand_start.clear();
    b.cand_start.push_back(0);
    for (std::size_t t = 0; t < team; ++t) {
      const MeshListBuffers::Part& q = b.part[t];
      b.grain.insert(b.grain.end(), q.grain.begin(), q.grain.end());
      b.cand.insert(b.cand.end(), q.cand.begin(), q.cand.end());
      for (std::uint32_t c : q.count) b.cand_start.push_back(b.cand_start.back() + c);
    }
    carry_by_grain(list.grain, list.slots, b.grain, b.slots);
    list.grain.swap(b.grain);
    list.cand_start.swap(b.cand_start);
    list.cand.swap(b.cand);
    list.slots.swap(b.slots);
  }
}

}  // namespace regolith
