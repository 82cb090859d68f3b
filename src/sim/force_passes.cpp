#include "sim/force_passes.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>

#include "granular/contact_batch.hpp"
#include "granular/contact_kernel.hpp"
#include "granular/pair_geometry.hpp"

// Sanitizer instrumentation of a flattened pass makes GCC take over ten minutes on this file;
// sanitizer builds check correctness, not speed, so they do without it.
#if defined(REGOLITH_SANITIZE_BUILD)
#define REGOLITH_FLATTEN
#else
#define REGOLITH_FLATTEN [[gnu::flatten]]
#endif

namespace regolith {

namespace {

// The largest overlap ratio so far, and this contact's: the division only when the ratio may be
// the larger (exact: o <= fl(fl(M r)(1 - 1e-12)) gives o / r < M, so fl(o / r) <= M).
inline void note_overlap_ratio(double& max_ratio, double overlap, double r_min) {
  if (overlap > max_ratio * r_min * (1.0 - 1e-12)) max_ratio = std::max(max_ratio, overlap / r_min);
}

// The rows rows[0 .. count) of the neighbour list, in that order, adding to the grains' forces
// and torques. `flatten` makes GCC inline the kernel and Eigen's small-vector loops into this one
// loop body (measured on the 2e4-grain bench: 3.1e6 -> 5.7e6 particle-steps/s on one thread).
template <class Law>
REGOLITH_FLATTEN PassStats pair_rows(Particles& p, NeighbourList& list, const PassContext& ctx,
                                     const std::uint32_t* rows, std::size_t count) {
  PassStats st;
  const Vec3* x = p.position.data();
  const Vec3* v = p.velocity.data();
  const Vec3* w = p.spin.data();
  const double* r = p.radius.data();
  Vec3* force = p.force.data();
  Vec3* torque = p.torque.data();
  // the entries keep the quantities of the sub-models in use (contact_law.hpp: HistoryLayout);
  // a compiled combination's layout is a constant, so only its fields move
  const HistoryLayout layout = law_history_layout<Law>(list.history.layout());
  const ContactHistory fresh;  // a contact not begun
  const PairSpace space = ctx.space;
  for (std::size_t q = 0; q < count; ++q) {
    const std::uint32_t i = rows[q];
    const std::uint32_t k0 = list.row_start[i], k1 = list.row_start[i + 1];
    if (k0 == k1) continue;
    const Vec3 xi = x[i];
    const double ri = r[i];
    const PairParams* row_params = ctx.pair_table + p.material[i] * ctx.n_materials;
    Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
    for (std::uint32_t k = k0; k < k1; ++k) {
      const std::uint32_t j = list.partner[k];
      const Vec3 d = space.displacement(xi, x[j]);
      const double dist2 = d.squaredNorm();
      const double rsum = ri + r[j];
      // a pair can close this gap in half a step, or is bonded across it
      const double reach = rsum + ctx.pair_gap_reach + ctx.bond_reach;
      double* entry = list.history.at(k);
      if (dist2 >= reach * reach) {
        // (an entry never touched is all default)
        if (history_begun(layout, entry)) store_history(layout, fresh, entry);
        continue;
      }
      const double dist = std::sqrt(dist2);
      ContactKinematics c;
      c.overlap = rsum - dist;
      c.normal = d * (1.0 / dist);
      // contact point halfway through the overlap: c = x_i + l_i n = x_j - l_j n
      const double li = ri - 0.5 * c.overlap, lj = r[j] - 0.5 * c.overlap;
      c.lever_i = li;
      c.relative_velocity =
          PairSpace::relative_velocity(v[i], v[j]) - (lj * w[j] + li * w[i]).cross(c.normal);
      c.relative_spin = w[i] - w[j];
      c.inv_reduced_mass = p.inv_mass[i] + p.inv_mass[j];
      c.reduced_mass = 1.0 / c.inv_reduced_mass;  // (from the inverses: a fixed grain's is 0)
      c.reduced_inertia = 1.0 / (p.inv_inertia[i] + p.inv_inertia[j]);
      c.effective_radius = li * lj / (li + lj);
      c.hertz_radius = ri * r[j] / rsum;
      ContactHistory h;
      load_history(layout, entry, h);
      const ContactResult res = contact_kernel<Law>(row_params[p.material[j]], c, h, ctx.dt);
      if (!res.touching) {
        if (h.begun()) store_history(layout, fresh, entry);
        continue;
      }
      store_history(layout, h, entry);
      const Vec3 nxf = c.normal.cross(res.force);
      fi += res.force;
      ti += li * nxf + res.couple;
      force[j] -= res.force;
      torque[j] += lj * nxf - res.couple;
      ++st.contacts;
      note_overlap_ratio(st.max_overlap_ratio, c.overlap, std::min(ri, r[j]));
    }
    force[i] += fi;
    torque[i] += ti;
  }
  return st;
}

// pair_rows for a law the batched kernel serves (granular/contact_batch.hpp): each row's
// entries within reach are gathered kBatchLanes at a time, computed side by side, then added to
// the grains' forces and torques in the order of pair_rows, with its arithmetic: the same
// results bit for bit (tests/unit/test_contact_batch.cpp).
template <class Law, bool kOnePair>
REGOLITH_FLATTEN PassStats pair_rows_batched(Particles& p, NeighbourList& list,
                                             const PassContext& ctx, const std::uint32_t* rows,
                                             std::size_t count) {
  constexpr bool kRolling = std::is_same_v<typename Law::Rolling, SdsRolling>;
  const PairParams& one = ctx.pair_table[0];
  PassStats st;
  const Vec3* x = p.position.data();
  const Vec3* v = p.velocity.data();
  const Vec3* w = p.spin.data();
  const double* r = p.radius.data();
  const double* inv_mass = p.inv_mass.data();
  Vec3* force = p.force.data();
  Vec3* torque = p.torque.data();
  const HistoryLayout layout = law_history_layout<Law>(list.history.layout());
  const ContactHistory fresh;
  const PairSpace space = ctx.space;
  ContactBatch b{};  // (lanes left unused by a last, short batch keep defined values)
  std::uint32_t lane_i[kBatchLanes], lane_j[kBatchLanes];
  double* lane_entry[kBatchLanes];
  bool lane_begun[kBatchLanes];
  // the row being summed, as pair_rows sums it before adding it to its grain
  std::uint32_t row = ~std::uint32_t(0);
  Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
  const auto add_row = [&] {
    if (row == ~std::uint32_t(0)) return;
    force[row] += fi;
    torque[row] += ti;
  };
  const auto run = [&](int lanes) {
    for (int l = lanes; l < kBatchLanes; ++l) {  // apart: not touching
      b.dist2[l] = 1.0;
      b.ri[l] = b.rj[l] = 0.0;
    }
    batch_kernel<kRolling, kOnePair>(b, one, ctx.dt);
    for (int l = 0; l < lanes; ++l) {
      if (lane_i[l] != row) {
        add_row();
        row = lane_i[l];
        fi.setZero();
        ti.setZero();
      }
      double* entry = lane_entry[l];
      if (b.touching[l] == 0.0) {
        if (lane_begun[l]) store_history(layout, fresh, entry);
        continue;
      }
      entry[layout.tangential] = b.tx[l];
      entry[layout.tangential + 1] = b.ty[l];
      entry[layout.tangential + 2] = b.tz[l];
      if constexpr (kRolling) {
        entry[layout.rolling] = b.rx[l];
        entry[layout.rolling + 1] = b.ry[l];
        entry[layout.rolling + 2] = b.rz[l];
      }
      entry[layout.closing] = b.closing[l];
      const std::uint32_t j = lane_j[l];
      const Vec3 f(b.fx[l], b.fy[l], b.fz[l]);
      fi += f;
      ti += Vec3(b.tix[l], b.tiy[l], b.tiz[l]);
      force[j] -= f;
      torque[j] += Vec3(b.tjx[l], b.tjy[l], b.tjz[l]);
      ++st.contacts;
      note_overlap_ratio(st.max_overlap_ratio, b.overlap[l], std::min(b.ri[l], b.rj[l]));
    }
  };
  // The entries go through two queues with no branch on the reach (which is taken at random,
  // ~40% of entries being beyond it, and cost more in mispredictions than the test itself):
  // each entry's slot is written to both, and the count of the one it belongs to moves on.
  // Within reach: gathered kBatchLanes at a time into the lanes (its kinematics recomputed, the
  // same arithmetic on the same inputs). Beyond: its history reset if begun, a branch almost
  // never taken (a contact just ended). Entries keep their order in the first queue, so the
  // forces are summed as before.
  std::uint32_t near_k[kBatchLanes], near_i[kBatchLanes];
  int n_near = 0;
  constexpr int kFarQueue = 64;
  std::uint32_t far_k[kFarQueue];
  int n_far = 0;
  const auto gather = [&](int lanes) {
    for (int n = 0; n < lanes; ++n) {
      const std::uint32_t i = near_i[n], k = near_k[n];
      const std::uint32_t j = list.partner[k];
      const Vec3 d = space.displacement(x[i], x[j]);
      const Vec3 dv = PairSpace::relative_velocity(v[i], v[j]);
      const Vec3& wi = w[i];
      const Vec3& wj = w[j];
      double* entry = list.history.at(k);
      b.dx[n] = d.x(), b.dy[n] = d.y(), b.dz[n] = d.z(), b.dist2[n] = d.squaredNorm();
      b.ri[n] = r[i], b.rj[n] = r[j];
      b.vx[n] = dv.x(), b.vy[n] = dv.y(), b.vz[n] = dv.z();
      b.wix[n] = wi.x(), b.wiy[n] = wi.y(), b.wiz[n] = wi.z();
      b.wjx[n] = wj.x(), b.wjy[n] = wj.y(), b.wjz[n] = wj.z();
      b.inv_mass[n] = inv_mass[i] + inv_mass[j];
      if constexpr (!kOnePair) {
        const PairParams& pp = ctx.pair_table[p.material[i] * ctx.n_materials + p.material[j]];
        b.k_n[n] = pp.k_n, b.damp_n[n] = pp.damp_n, b.k_t[n] = pp.k_t, b.damp_t[n] = pp.damp_t;
        b.mu_s[n] = pp.mu_s, b.k_r[n] = pp.k_r, b.damp_r[n] = pp.damp_r, b.mu_r[n] = pp.mu_r;
      }
      b.tx[n] = entry[layout.tangential], b.ty[n] = entry[layout.tangential + 1],
      b.tz[n] = entry[layout.tangential + 2];
      if constexpr (kRolling) {
        b.rx[n] = entry[layout.rolling], b.ry[n] = entry[layout.rolling + 1],
        b.rz[n] = entry[layout.rolling + 2];
      }
      b.closing[n] = entry[layout.closing];
      lane_begun[n] = history_begun(layout, entry);
      lane_i[n] = i, lane_j[n] = j, lane_entry[n] = entry;
    }
    run(lanes);
  };
  const std::size_t n_entries = list.partner.size();
  const auto reset_far = [&](int count_far) {
    for (int f = 0; f < count_far; ++f) {
      double* entry = list.history.at(far_k[f]);
      if (history_begun(layout, entry)) store_history(layout, fresh, entry);
    }
  };
  for (std::size_t q = 0; q < count; ++q) {
    const std::uint32_t i = rows[q];
    const std::uint32_t k0 = list.row_start[i], k1 = list.row_start[i + 1];
    if (k0 == k1) continue;
    const Vec3 xi = x[i];
    const double ri = r[i];
    for (std::uint32_t k = k0; k < k1; ++k) {
      {  // the partner's motion and the history 16 entries on, from memory into the cache
         // before they are read (1e5 grains, whose state outgrows the L2 cache: pairs stage -6%
         // with the motion, -3% more with the history; at 2e4 +1%, within the noise)
        const std::size_t ahead = std::min<std::size_t>(k + 16, n_entries - 1);
        const std::uint32_t jp = list.partner[ahead];
        __builtin_prefetch(x + jp);
        __builtin_prefetch(v + jp);
        __builtin_prefetch(w + jp);
        __builtin_prefetch(list.history.at(ahead), 1);
      }
      const std::uint32_t j = list.partner[k];
      const double dist2 = space.displacement(xi, x[j]).squaredNorm();
      const double reach = ri + r[j] + ctx.pair_gap_reach + ctx.bond_reach;
      const int within = dist2 < reach * reach;
      near_k[n_near] = k, near_i[n_near] = i;
      far_k[n_far] = k;
      n_near += within;
      n_far += 1 - within;
      if (n_near == kBatchLanes) {
        gather(kBatchLanes);
        n_near = 0;
      }
      if (n_far == kFarQueue) {
        reset_far(kFarQueue);
        n_far = 0;
      }
    }
  }
  if (n_near > 0) gather(n_near);
  reset_far(n_far);
  add_row();
  return st;
}

// The same for CPUs with AVX2 (four doubles a vector instruction; no fused multiply-add, which
// would change the round-off): chosen at run time, so the generic build keeps running anywhere.
#if defined(__x86_64__) && !defined(__AVX2__) && !defined(REGOLITH_SANITIZE_BUILD)
#define REGOLITH_BATCH_AVX2 1
template <class Law, bool kOnePair>
[[gnu::target("avx2")]] REGOLITH_FLATTEN PassStats pair_rows_batched_avx2(Particles& p,
                                                                          NeighbourList& list,
                                                                          const PassContext& ctx,
                                                                          const std::uint32_t* rows,
                                                                          std::size_t count) {
  return pair_rows_batched<Law, kOnePair>(p, list, ctx, rows, count);
}
bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

std::atomic<PairKernel> g_pair_kernel{PairKernel::kAuto};

// How the pass of a law the batched kernel serves computes its contacts, by the process-wide
// choice and the CPU.
enum class BatchForm { kScalar, kGeneric, kAvx2 };
BatchForm batch_form() {
  const PairKernel choice = g_pair_kernel.load(std::memory_order_relaxed);
  if (choice == PairKernel::kScalar) return BatchForm::kScalar;
#if defined(REGOLITH_BATCH_AVX2)
  if (choice == PairKernel::kAuto && cpu_has_avx2()) return BatchForm::kAvx2;
#endif
  return BatchForm::kGeneric;
}

using RowsFn = PassStats (*)(Particles&, NeighbourList&, const PassContext&, const std::uint32_t*,
                             std::size_t);

// The rows function of a pass for `Law`: batched where the law and the choice allow it, with
// the parameters of the one pair of a single material held outside the lanes.
template <class Law>
RowsFn rows_fn(std::size_t n_materials) {
  if constexpr (kBatchable<Law>) {
    const bool one = n_materials == 1;
    switch (batch_form()) {
      case BatchForm::kScalar:
        break;
      case BatchForm::kAvx2:
#if defined(REGOLITH_BATCH_AVX2)
        return one ? pair_rows_batched_avx2<Law, true> : pair_rows_batched_avx2<Law, false>;
#endif
      case BatchForm::kGeneric:
        return one ? pair_rows_batched<Law, true> : pair_rows_batched<Law, false>;
    }
  }
  return pair_rows<Law>;
}

// All rows: the slabs of the neighbour list in three colours, the slabs of one colour side by
// side (no two write the same grain: neighbour_list.hpp), then the rows of the large grains.
// Every grain receives its contributions in an order fixed by the list alone: bit-identical
// results for any thread count. Each thread takes the slabs of its own share of a colour first
// (the same share of memory as in the other loops of the step), then helps the others
// (core/work_ranges.hpp), so a thread that the machine slows down takes fewer of them.
template <class Law>
PassStats pair_pass(Particles& p, NeighbourList& list, const PassContext& ctx) {
  if (law_history_layout<Law>(list.history.layout()) != list.history.layout())
    throw std::logic_error("the neighbour list's history layout is not its contact law's");
  std::int64_t contacts = 0;
  double max_ratio = 0;
  const long n_slabs = long(list.slab_count());
  const auto& large = list.large_slots();
  const int threads = std::max(1, ctx.threads);
  WorkRanges own[kPassWork];
  WorkRanges* work = ctx.work ? ctx.work : own;
  for (long colour = 0; colour < 3; ++colour)  // slabs colour, colour + 3, ...
    work[colour].reset(std::uint32_t(std::max(0L, (n_slabs - colour + 2) / 3)), threads);
  // Each wait costs most when another process shares the cores (a thread waits for its
  // descheduled partner), so the pass waits only where it must: between colours, and before the
  // large grains if there are any; the region's end waits for the last colour.
  const bool any_large = !large.empty();
  const RowsFn rows = rows_fn<Law>(ctx.n_materials);
#pragma omp parallel num_threads(threads) reduction(+ : contacts) reduction(max : max_ratio)
  {
    const int t = omp_get_thread_num();
    for (long colour = 0; colour < 3; ++colour) {
      for (long u; (u = work[colour].next(t)) >= 0;) {
        const long s = colour + 3 * u;
        const std::uint32_t b = list.slab_start[s], e = list.slab_start[s + 1];
        const PassStats st = rows(p, list, ctx, list.slab_rows.data() + b, e - b);
        contacts += st.contacts;
        max_ratio = std::max(max_ratio, st.max_overlap_ratio);
      }
      // (the barrier keeps colours apart)
      if (colour < 2 || any_large) {
#pragma omp barrier
      }
    }
    if (any_large) {
#pragma omp single nowait
      {
        const PassStats st = rows(p, list, ctx, large.data(), large.size());
        contacts += st.contacts;
        max_ratio = std::max(max_ratio, st.max_overlap_ratio);
      }
    }
  }
  return {contacts, max_ratio};
}

// One grain-wall contact of grain i with overlap (<= 0 for a gap the pair may close within the
// step) and normal (from the grain to the wall, world frame) already known: the kernel, the
// forces on the grain, the wall's sums, the record. False, with the history reset, if the grain
// does not touch the wall within the step.
template <class Law>
inline bool grain_wall_contact(Particles& p, const Wall& wall, const PairParams* wall_row,
                               const PassContext& ctx, std::uint32_t i, double overlap,
                               const Vec3& normal, ContactHistory& h, Vec3& fw, Vec3& tw,
                               std::vector<ContactRecord>* rec, PassStats& st) {
  const double ri = p.radius[i];
  ContactKinematics c;
  c.overlap = overlap;
  c.normal = normal;
  const double li = ri - 0.5 * c.overlap;
  c.lever_i = li;
  const Vec3 contact_point = p.position[i] + li * c.normal;
  c.relative_velocity =
      wall.velocity_at(contact_point) - p.velocity[i] - li * p.spin[i].cross(c.normal);
  c.relative_spin = p.spin[i] - wall.angular_velocity;
  c.reduced_mass = p.mass[i] / (1.0 + p.mass[i] * wall.inv_mass);  // m M / (m + M)
  c.inv_reduced_mass = p.inv_mass[i] + wall.inv_mass;
  c.reduced_inertia = 1.0 / p.inv_inertia[i];
  c.effective_radius = li;
  c.hertz_radius = ri;
  const ContactResult res =
      contact_kernel<Law>(wall_row[p.material[i] * ctx.n_materials], c, h, ctx.dt);
  if (!res.touching) {
    h = ContactHistory{};
    return false;
  }
  p.force[i] += res.force;
  p.torque[i] += li * c.normal.cross(res.force) + res.couple;
  fw -= res.force;
  tw += (contact_point - wall.origin).cross(-res.force) - res.couple;
  if (rec) rec->push_back({0, i, contact_point, c.normal, -res.force, c.overlap});
  ++st.contacts;
  note_overlap_ratio(st.max_overlap_ratio, c.overlap, ri);
  return true;
}

// Candidates [k0, k1) of one analytic wall's list; `flatten` as in pair_rows.
template <class Law>
REGOLITH_FLATTEN PassStats wall_rows(Particles& p, const Wall& wall, WallContactList& list,
                                     const PassContext& ctx, std::size_t k0, std::size_t k1,
                                     Vec3& fw, Vec3& tw, std::vector<ContactRecord>* rec) {
  PassStats st;
  const PairParams* wall_row = ctx.pair_table + wall.material;  // column of the wall material
  const HistoryLayout layout = law_history_layout<Law>(list.history.layout());  // as pair_rows
  const ContactHistory fresh;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = list.grain[k];
    double* entry = list.history.at(k);
    const SurfacePoint sp = wall.closest(p.position[i]);
    const double gap = sp.distance - p.radius[i];
    // the overlap x + u s is positive somewhere in [-dt/2, dt/2] only if |u| dt/2 > gap: a
    // contact that begins, or ended, within the half step (contact_kernel)
    if (gap > ctx.bond_reach &&
        std::abs((p.velocity[i] - wall.velocity_at(sp.point)).dot(sp.normal)) * ctx.dt <=
            2 * (gap - ctx.bond_reach)) {
      // (a contact not begun holds the fresh history already: one read instead of the writes)
      if (history_begun(layout, entry)) store_history(layout, fresh, entry);
      continue;
    }
    ContactHistory h;
    load_history(layout, entry, h);
    grain_wall_contact<Law>(p, wall, wall_row, ctx, i, p.radius[i] - sp.distance, sp.normal, h, fw,
                            tw, rec, st);
    store_history(layout, h, entry);
  }
  return st;
}

// The slot of `slots` not yet taken this step whose last normal is nearest `normal`, within 60
// degrees, or -1: the contact continues that slot's contact and takes over its springs.
template <std::size_t K>
int continued_slot(const std::array<MeshContactSlot, K>& slots, const bool* taken,
                   const Vec3& normal) {
  int best = -1;
  double best_cos = 0.5;  // a contact continues a slot within 60 degrees
  for (int s = 0; s < int(K); ++s) {
    if (taken[s] || slots[s].normal.isZero()) continue;
    const double cs = slots[s].normal.dot(normal);
    if (cs > best_cos) {
      best_cos = cs;
      best = s;
    }
  }
  return best;
}

// Candidates [k0, k1) of one mesh wall's list: the contacts of each grain with the mesh
// (walls/mesh_contact.hpp), each taking over the history of the slot its normal continues.
template <class Law>
REGOLITH_FLATTEN PassStats mesh_rows(Particles& p, const Wall& wall, MeshContactList& list,
                                     const PassContext& ctx, std::size_t k0, std::size_t k1,
                                     Vec3& fw, Vec3& tw, std::vector<ContactRecord>* rec) {
  PassStats st;
  const PairParams* wall_row = ctx.pair_table + wall.material;
  const MeshGeometry& g = *wall.mesh;
  const Mat3 to_local = wall.frame.transpose();
  // m/s, bound on the speed of the mesh's surface (it lies within extent() of the origin)
  const double wall_speed =
      wall.linear_velocity.norm() + wall.angular_velocity.norm() * wall.extent();
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = list.grain[k];
    const double ri = p.radius[i];
    const Vec3 local = to_local * (p.position[i] - wall.origin);
    MeshContactPoint mc[kMaxMeshContacts];
    // grains closing on the mesh within half a step are in contact already (contact_kernel)
    const double reach = 0.5 * ctx.dt * (p.velocity[i].norm() + wall_speed) + ctx.bond_reach;
    const int count = mesh_contacts(g, local, ri + reach, list.cand.data() + list.cand_start[k],
                                    list.cand_start[k + 1] - list.cand_start[k], mc);
    auto& slots = list.slots[k];
    std::array<MeshContactSlot, kMaxMeshContacts> next{};
    bool taken[kMaxMeshContacts] = {false, false, false, false};
    for (int m = 0; m < count; ++m) {
      const int best = continued_slot(slots, taken, mc[m].normal);
      next[m].normal = mc[m].normal;
      if (best >= 0) next[m].history = slots[best].history;
      if (grain_wall_contact<Law>(p, wall, wall_row, ctx, i, ri - mc[m].distance,
                                  wall.frame * mc[m].normal, next[m].history, fw, tw, rec, st)) {
        if (best >= 0) taken[best] = true;
      } else {
        next[m] = MeshContactSlot{};  // a gap not closed within the step keeps no slot
      }
    }
    slots = next;
  }
  return st;
}

// Candidates [k0, k1) of one group's list: each grain's closest point on every member it is a
// candidate of, the contacts group_contacts keeps of them (one per feature of the union
// surface), each taking over the history of the slot its normal continues, as on a mesh.
// `sums` holds each member's force and torque (2 per member, in member order).
template <class Law>
REGOLITH_FLATTEN PassStats group_rows(Particles& p, const std::vector<Wall>& walls,
                                      const WallGroup& g, GroupContactList& list,
                                      const PassContext& ctx, std::size_t k0, std::size_t k1,
                                      Vec3* sums, std::vector<ContactRecord>* rec) {
  PassStats st;
  // slot normals in the frame of the first wall: the members move as one rigid surface
  const Mat3 to_first = walls[g.walls.front()].frame.transpose();
  constexpr std::size_t kStack = 16;
  MemberPoint stack[kStack];
  std::vector<MemberPoint> heap;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = list.grain[k];
    const double ri = p.radius[i];
    const std::uint32_t m0 = list.member_start[k], n = list.member_start[k + 1] - m0;
    MemberPoint* pts = stack;
    if (n > kStack) {
      heap.resize(n);
      pts = heap.data();
    }
    for (std::uint32_t c = 0; c < n; ++c) {
      const std::uint16_t m = list.member[m0 + c];
      const Wall& wall = walls[g.walls[m]];
      const SurfacePoint sp = wall.closest(p.position[i]);
      const double gap = sp.distance - ri;
      // within reach exactly as on a wall of its own (wall_rows)
      const bool reach =
          !(gap > ctx.bond_reach &&
            std::abs((p.velocity[i] - wall.velocity_at(sp.point)).dot(sp.normal)) * ctx.dt <=
                2 * (gap - ctx.bond_reach));
      pts[c] = {sp, m, reach};
    }
    int keep[kMaxGroupContacts];
    const int count = group_contacts(walls, g, p.position[i], ri, pts, n, keep);
    auto& slots = list.slots[k];
    std::array<MeshContactSlot, kMaxGroupContacts> next{};
    bool taken[kMaxGroupContacts] = {false, false, false, false};
    for (int q = 0; q < count; ++q) {
      const MemberPoint& mp = pts[keep[q]];
      const Wall& wall = walls[g.walls[mp.member]];
      next[q].normal = to_first * mp.surface.normal;
      const int best = continued_slot(slots, taken, next[q].normal);
      if (best >= 0) next[q].history = slots[best].history;
      if (grain_wall_contact<Law>(p, wall, ctx.pair_table + wall.material, ctx, i,
                                  ri - mp.surface.distance, mp.surface.normal, next[q].history,
                                  sums[2 * mp.member], sums[2 * mp.member + 1], rec, st)) {
        if (best >= 0) taken[best] = true;
        if (rec) rec->back().wall = g.walls[mp.member];
      } else {
        next[q] = MeshContactSlot{};  // a gap not closed within the step keeps no slot
      }
    }
    slots = next;
  }
  return st;
}

// A candidate list in fixed chunks of kWallChunk candidates, shared out as the pair pass's slabs;
// each chunk sums the force and torque on each of the n_walls walls it serves apart, and the
// chunks' sums are added to sums[2 w], sums[2 w + 1] in chunk order: the same sums for any thread
// count. A grain appears once per list, so the threads write disjoint grains.
constexpr std::size_t kWallChunk = 256;
constexpr long kMinParallelChunks = 16;

template <class List, class Rows>
PassStats split_wall_list(Particles& p, List& list, const PassContext& ctx, std::size_t n_walls,
                          Vec3* sums, Rows rows) {
  const std::size_t k_count = list.grain.size();
  const long chunks = long((k_count + kWallChunk - 1) / kWallChunk);
  const std::size_t stride = 2 * n_walls;
  std::vector<Vec3>& part = *ctx.wall_scratch;
  part.assign(stride * std::size_t(chunks), Vec3::Zero());
  std::int64_t contacts = 0;
  double max_ratio = 0;
  // A short list (a few thousand candidates: ~0.1 ms of work) runs on the calling thread: a
  // parallel region costs more than it saves, most of all when another process shares the cores.
  const int threads = chunks >= kMinParallelChunks ? std::max(1, ctx.threads) : 1;
  WorkRanges own;
  WorkRanges& work = ctx.work ? ctx.work[0] : own;
  work.reset(std::uint32_t(chunks), threads);
#pragma omp parallel num_threads(threads) reduction(+ : contacts) reduction(max : max_ratio)
  {
    const int t = omp_get_thread_num();
    std::vector<ContactRecord>* rec = ctx.records ? &ctx.records[t] : nullptr;
    for (long c; (c = work.next(t)) >= 0;) {
      const std::size_t k0 = std::size_t(c) * kWallChunk, k1 = std::min(k0 + kWallChunk, k_count);
      const PassStats st = rows(p, list, ctx, k0, k1, &part[stride * std::size_t(c)], rec);
      contacts += st.contacts;
      max_ratio = std::max(max_ratio, st.max_overlap_ratio);
    }
  }
  for (long c = 0; c < chunks; ++c)
    for (std::size_t s = 0; s < stride; ++s) sums[s] += part[stride * std::size_t(c) + s];
  return {contacts, max_ratio};
}

// One mesh wall's list through split_wall_list, the wall's sums in place.
template <class List, class Rows>
PassStats one_wall_pass(Particles& p, const Wall& wall, List& list, const PassContext& ctx,
                        Vec3& wall_force, Vec3& wall_torque, Rows rows) {
  Vec3 sums[2] = {wall_force, wall_torque};
  const PassStats st =
      split_wall_list(p, list, ctx, 1, sums,
                      [&wall, rows](Particles& q, List& l, const PassContext& c, std::size_t k0,
                                    std::size_t k1, Vec3* s, std::vector<ContactRecord>* rec) {
                        return rows(q, wall, l, c, k0, k1, s[0], s[1], rec);
                      });
  wall_force = sums[0];
  wall_torque = sums[1];
  return st;
}

// The analytic walls in chunks of kWallGrainChunk grain slots, shared out as the pair pass's slabs
// (core/work_ranges.hpp): chunk c takes the candidates of grains [c G, (c + 1) G) from every wall's
// list (each ascends by grain), wall by wall, so a grain receives its walls' contributions in the
// order of `ids` and no two threads write one grain, whichever wall; each chunk sums each wall's
// force and torque apart, and the chunks' sums are added in chunk order: the same for any thread
// count. One parallel region for all the walls (a region per wall, serial below 4,096 candidates,
// left ~11% of a 2-thread step on one thread at 2e4 grains).
constexpr std::uint32_t kWallGrainChunk = 1024;
constexpr std::size_t kMinParallelWallCandidates = 1024;

template <class Law>
PassStats wall_pass(Particles& p, const std::vector<Wall>& walls, const std::uint32_t* ids,
                    std::size_t n_ids, std::vector<WallContactList>& lists, const PassContext& ctx,
                    Vec3* wall_force, Vec3* wall_torque, std::int64_t* wall_contacts) {
  const std::size_t n = p.size();
  const long chunks = long((n + kWallGrainChunk - 1) / kWallGrainChunk);
  const std::size_t stride = 2 * n_ids;
  std::vector<Vec3>& part = *ctx.wall_scratch;
  part.assign(stride * std::size_t(chunks), Vec3::Zero());
  std::size_t candidates = 0;
  for (std::size_t q = 0; q < n_ids; ++q) candidates += lists[ids[q]].grain.size();
  std::int64_t contacts = 0;
  double max_ratio = 0;
  const int threads = candidates >= kMinParallelWallCandidates ? std::max(1, ctx.threads) : 1;
  WorkRanges own;
  WorkRanges& work = ctx.work ? ctx.work[0] : own;
  work.reset(std::uint32_t(chunks), threads);
#pragma omp parallel num_threads(threads) reduction(+ : contacts) reduction(max : max_ratio)
  for (long c; (c = work.next(omp_get_thread_num())) >= 0;) {
    const std::uint32_t g0 = std::uint32_t(c) * kWallGrainChunk;
    const std::uint32_t g1 = std::uint32_t(std::min<std::size_t>(n, g0 + kWallGrainChunk));
    for (std::size_t q = 0; q < n_ids; ++q) {
      const Wall& wall = walls[ids[q]];
      WallContactList& list = lists[ids[q]];
      const auto b = list.grain.begin();
      const auto k0 = std::lower_bound(b, list.grain.end(), g0);
      const auto k1 = std::lower_bound(k0, list.grain.end(), g1);
      if (k0 == k1) continue;
      std::vector<ContactRecord>* rec =
          ctx.records && wall.body >= 0 ? &ctx.records[omp_get_thread_num()] : nullptr;
      const std::size_t first = rec ? rec->size() : 0;
      Vec3* s = &part[stride * std::size_t(c) + 2 * q];
      const PassStats st = wall_rows<Law>(p, wall, list, ctx, std::size_t(k0 - b),
                                          std::size_t(k1 - b), s[0], s[1], rec);
      for (std::size_t r = first; rec && r < rec->size(); ++r) (*rec)[r].wall = ids[q];
        // an integer sum: the same in any order, whichever thread adds first
#pragma omp atomic
      wall_contacts[ids[q]] += st.contacts;
      contacts += st.contacts;
      max_ratio = std::max(max_ratio, st.max_overlap_ratio);
    }
  }
  for (long c = 0; c < chunks; ++c)
    for (std::size_t q = 0; q < n_ids; ++q) {
      wall_force[ids[q]] += part[stride * std::size_t(c) + 2 * q];
      wall_torque[ids[q]] += part[stride * std::size_t(c) + 2 * q + 1];
    }
  return {contacts, max_ratio};
}

template <class Law>
PassStats mesh_pass(Particles& p, const Wall& wall, MeshContactList& list, const PassContext& ctx,
                    Vec3& wall_force, Vec3& wall_torque) {
  return one_wall_pass(p, wall, list, ctx, wall_force, wall_torque, mesh_rows<Law>);
}

template <class Law>
PassStats group_pass(Particles& p, const std::vector<Wall>& walls, const WallGroup& g,
                     GroupContactList& list, const PassContext& ctx, Vec3* wall_force,
                     Vec3* wall_torque) {
  std::vector<Vec3> sums(2 * g.walls.size(), Vec3::Zero());
  const PassStats st = split_wall_list(
      p, list, ctx, g.walls.size(), sums.data(),
      [&walls, &g](Particles& q, GroupContactList& l, const PassContext& c, std::size_t k0,
                   std::size_t k1, Vec3* s, std::vector<ContactRecord>* rec) {
        return group_rows<Law>(q, walls, g, l, c, k0, k1, s, rec);
      });
  for (std::size_t m = 0; m < g.walls.size(); ++m) {
    wall_force[g.walls[m]] += sums[2 * m];
    wall_torque[g.walls[m]] += sums[2 * m + 1];
  }
  return st;
}

// The combinations compiled on their own (flattened): those of the bundled scenarios, the
// benchmarks and Hertz-Mindlin. Every other combination runs through RuntimeLaw, which picks
// each stage's sub-model per pair: the same results, somewhat slower. Compiling all 162
// combinations would take most of an hour on two cores.
using Compiled = std::tuple<
    ContactLaw<HookeNormal, LinearHistoryTangential, NoRolling, NoTwisting, NoCohesion>,
    ContactLaw<HookeNormal, LinearHistoryTangential, SdsRolling, NoTwisting, NoCohesion>,
    ContactLaw<HookeNormal, LinearHistoryTangential, KineticRolling, NoTwisting, NoCohesion>,
    ContactLaw<HookeNormal, LinearHistoryTangential, SdsRolling, SdsTwisting, NoCohesion>,
    ContactLaw<HookeNormal, LinearHistoryTangential, SdsRolling, NoTwisting, LinearCohesion>,
    ContactLaw<HertzNormal, MindlinTangential, NoRolling, NoTwisting, NoCohesion>,
    ContactLaw<HertzNormal, MindlinTangential, SdsRolling, NoTwisting, NoCohesion>>;

template <class Law>
ContactModelChoice choice_of() {
  ContactModelChoice c;
  c.normal = NormalModel(index_in<typename Law::Normal>(NormalModels{}));
  c.tangential = TangentialModel(index_in<typename Law::Tangential>(TangentialModels{}));
  c.rolling = RollingModel(index_in<typename Law::Rolling>(RollingModels{}));
  c.twisting = TwistingModel(index_in<typename Law::Twisting>(TwistingModels{}));
  c.cohesion = CohesionModel(index_in<typename Law::Cohesion>(CohesionModels{}));
  return c;
}

struct Passes {
  PairPass pair;
  WallPass wall;
  MeshPass mesh;
  GroupPass group;
};

template <class Law>
Passes passes_of() {
  return {pair_pass<Law>, wall_pass<Law>, mesh_pass<Law>, group_pass<Law>};
}

// The compiled passes for the pairs' one common combination, or RuntimeLaw's.
template <std::size_t... K>
Passes passes_for(const std::vector<PairParams>& table, std::index_sequence<K...>) {
  Passes out = passes_of<RuntimeLaw>();
  if (table.empty()) return out;
  const ContactModelChoice c = table.front().models;
  for (const PairParams& p : table)
    if (!(p.models == c)) return out;
  ((choice_of<std::tuple_element_t<K, Compiled>>() == c
        ? (void)(out = passes_of<std::tuple_element_t<K, Compiled>>())
        : (void)0),
   ...);
  return out;
}

Passes passes_for(const std::vector<PairParams>& table) {
  return passes_for(table, std::make_index_sequence<std::tuple_size_v<Compiled>>{});
}

// Whether `pass` is the pair pass of a compiled law the batched kernel serves.
template <std::size_t... K>
bool batchable_pass(PairPass pass, std::index_sequence<K...>) {
  return ((kBatchable<std::tuple_element_t<K, Compiled>> &&
           pass == pair_pass<std::tuple_element_t<K, Compiled>>) ||
          ...);
}

}  // namespace

PairPass pair_pass_for(const std::vector<PairParams>& table) {
  return passes_for(table).pair;
}
WallPass wall_pass_for(const std::vector<PairParams>& table) {
  return passes_for(table).wall;
}
MeshPass mesh_pass_for(const std::vector<PairParams>& table) {
  return passes_for(table).mesh;
}
bool compiled_combination(const std::vector<PairParams>& table) {
  return passes_for(table).pair != pair_pass<RuntimeLaw>;
}
GroupPass group_pass_for(const std::vector<PairParams>& table) {
  return passes_for(table).group;
}

void set_pair_kernel(PairKernel k) {
  g_pair_kernel.store(k, std::memory_order_relaxed);
}

std::string pair_kernel_name(const std::vector<PairParams>& table) {
  const bool batchable = batchable_pass(passes_for(table).pair,
                                        std::make_index_sequence<std::tuple_size_v<Compiled>>{});
  if (!batchable) return "scalar";
  switch (batch_form()) {
    case BatchForm::kScalar:
      return "scalar";
    case BatchForm::kAvx2:
      return "batched, AVX2";
    case BatchForm::kGeneric:
      break;
  }
  return "batched";
}

}  // namespace regolith
