#include "walls/wall_contacts.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <functional>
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

// As carry_by_grain, for a history store: `to` takes the layout `layout`.
void carry_by_grain(const std::vector<std::uint32_t>& from_grain, const HistoryStore& from,
                    const std::vector<std::uint32_t>& to_grain, HistoryStore& to,
                    const HistoryLayout& layout) {
  to = HistoryStore(layout);
  to.resize(to_grain.size());
  const bool same = from.layout() == layout;
  std::size_t a = 0;
  for (std::size_t b = 0; b < to_grain.size() && a < from_grain.size(); ++b) {
    while (a < from_grain.size() && from_grain[a] < to_grain[b]) ++a;
    if (a < from_grain.size() && from_grain[a] == to_grain[b]) {
      if (same)
        to.copy(b, from, a);
      else
        to.store(b, from.load(a));
    }
  }
}

// Contact slots, K per listed grain: the normal of each slot's last step (zero: free) and its
// history, as (k,K,3) and (k,K,...) fields.
template <std::size_t K>
void serialize_slots(StateArchive& ar, std::vector<std::array<MeshContactSlot, K>>& rows,
                     const char* normal_unit) {
  std::vector<Vec3> normal;
  std::vector<ContactHistory> history;
  for (const auto& row : rows)
    for (const MeshContactSlot& q : row) {
      normal.push_back(q.normal);
      history.push_back(q.history);
    }
  ar.field("slot_normal", normal, normal_unit, K);
  serialize_history(ar, history, K);
  if (!ar.reading()) return;
  if (history.size() != normal.size()) ar.fail("slot_normal and history differ in length");
  rows.resize(normal.size() / K);
  for (std::size_t i = 0; i < normal.size(); ++i) rows[i / K][i % K] = {normal[i], history[i]};
}

// Whether grain (ascending) and start are a CSR list over `entries` entries.
bool is_csr(const std::vector<std::uint32_t>& grain, const std::vector<std::uint32_t>& start,
            std::size_t entries) {
  if (grain.empty() && start.empty()) return entries == 0;
  return start.size() == grain.size() + 1 && start.front() == 0 && start.back() == entries &&
         std::is_sorted(start.begin(), start.end()) &&
         std::adjacent_find(grain.begin(), grain.end(), std::greater_equal<>()) == grain.end();
}

bool grains_below(const std::vector<std::uint32_t>& grain, std::size_t n) {
  return grain.empty() || grain.back() < n;  // ascending
}

}  // namespace

void WallContactList::serialize(StateArchive& ar) {
  ar.field("grain", grain, "1");  // grain slot, ascending
  history.serialize(ar);
  if (ar.reading() && history.size() != grain.size()) ar.fail("grain and history differ in length");
}

void MeshContactList::serialize(StateArchive& ar) {
  ar.field("grain", grain, "1");            // grain slot, ascending
  ar.field("cand_start", cand_start, "1");  // (k+1) offsets into cand
  ar.field("cand", cand, "1");              // candidate triangle
  serialize_slots(ar, slots, "1 (unit normal in the wall frame; zero: a free slot)");
  if (ar.reading() && (!is_csr(grain, cand_start, cand.size()) || slots.size() != grain.size()))
    ar.fail("grain, cand_start, cand and the slots are no CSR list");
}

bool MeshContactList::fits(std::size_t grains, std::size_t triangles) const {
  return is_csr(grain, cand_start, cand.size()) && slots.size() == grain.size() &&
         grains_below(grain, grains) &&
         std::all_of(cand.begin(), cand.end(), [&](std::uint32_t t) { return t < triangles; });
}

void GroupContactList::serialize(StateArchive& ar) {
  ar.field("grain", grain, "1");                // grain slot, ascending
  ar.field("member_start", member_start, "1");  // (k+1) offsets into member
  ar.field("member", member, "1");              // position of the wall in the group
  serialize_slots(ar, slots, "1 (unit normal in the frame of the group's first wall; zero: free)");
  if (ar.reading() && (!is_csr(grain, member_start, member.size()) || slots.size() != grain.size()))
    ar.fail("grain, member_start, member and the slots are no CSR list");
}

bool GroupContactList::fits(std::size_t grains, std::size_t members) const {
  return is_csr(grain, member_start, member.size()) && slots.size() == grain.size() &&
         grains_below(grain, grains) &&
         std::all_of(member.begin(), member.end(), [&](std::uint16_t m) { return m < members; });
}

void rebuild_wall_lists(const Particles& p, const std::vector<Wall>& walls, double skin,
                        std::vector<WallContactList>& lists, int threads,
                        const HistoryLayout& layout) {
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
        if (!p.fixed(i) && wall.closest(p.position[i]).distance < p.radius[i] + skin)
          part[t].push_back(static_cast<std::uint32_t>(i));
    }
    WallContactList fresh;
    for (auto& v : part) fresh.grain.insert(fresh.grain.end(), v.begin(), v.end());
    carry_by_grain(lists[w].grain, lists[w].history, fresh.grain, fresh.history, layout);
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
    for (std::uint32_t w : members)
      wall_lists[w] = {{}, HistoryStore(wall_lists[w].history.layout())};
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
        if (p.fixed(i)) continue;  // (a fixed grain is part of the boundary: no wall contacts)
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

// A history store with its entries gathered in `order` (the same layout).
void gather(const std::vector<std::uint32_t>& order, HistoryStore& h) {
  HistoryStore out(h.layout());
  out.resize(order.size());
  for (std::size_t q = 0; q < order.size(); ++q) out.copy(q, h, order[q]);
  std::swap(h, out);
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
