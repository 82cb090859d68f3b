// The contact passes of a step (grain-grain, grain-wall, grain-mesh), each instantiated for the
// compiled combinations of sub-models and for the per-pair runtime choice (force_passes.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "../core/work_ranges.hpp"
#include "../granular/contact_law.hpp"
#include "../granular/neighbour_list.hpp"
#include "../granular/pair_geometry.hpp"
#include "../granular/particles.hpp"
#include "../walls/wall.hpp"
#include "../walls/wall_contacts.hpp"
#include "../walls/wall_groups.hpp"

namespace regolith {

struct PassStats {
  std::int64_t contacts = 0;
  double max_overlap_ratio = 0;
};

// One grain-wall contact as recorded for output (on request: `output.body_contacts`).
struct ContactRecord {
  std::uint32_t wall = 0;   // index of the wall (set by the caller)
  std::uint32_t grain = 0;  // grain slot
  Vec3 point;               // m, contact point
  Vec3 normal;              // unit, from the grain towards the wall
  Vec3 force;               // N, on the wall (minus the force on the grain)
  double overlap = 0;       // m
};

// Shared inputs of a pass.
struct PassContext {
  const PairParams* pair_table;  // [a * n_materials + b]
  std::size_t n_materials;
  double dt;  // s
  int threads;
  // m: a grain pair whose gap is below this may close it within half a step (the largest grain
  // speed times dt): the kernel resolves contact onset within the step (contact_law.hpp)
  double pair_gap_reach = 0;
  double bond_reach = 0;  // m, bound on the range of cohesive bonds (0 without cohesion)
  PairSpace space;        // the pairs' geometry: nearest images along periodic axes
  std::vector<ContactRecord>* records = nullptr;  // per thread, or null: wall passes record there
  std::vector<Vec3>* wall_scratch = nullptr;      // the wall passes' per-chunk sums
  // kPassWork of them, or null: the threads' shares of a pass's loops (core/work_ranges.hpp),
  // reset by each pass
  WorkRanges* work = nullptr;
};
inline constexpr int kPassWork = 3;

// Grain-grain contacts over the neighbour list, added to the grains' forces and torques in an
// order that does not depend on the thread count (slab colours: granular/neighbour_list.hpp).
using PairPass = PassStats (*)(Particles& grains, NeighbourList& list, const PassContext& ctx);

// Grain-wall contacts of the analytic walls walls[ids[0 .. n_ids)] over their candidate lists
// (lists[w] for wall w), all in one pass: adds to the grains' forces and torques, each grain's
// walls in the order of `ids`, and adds each wall's force and torque to wall_force[w],
// wall_torque[w] and its number of contacts to wall_contacts[w]. Records (walls on a body, when
// ctx.records is set) carry their wall's index.
using WallPass = PassStats (*)(Particles& grains, const std::vector<Wall>& walls,
                               const std::uint32_t* ids, std::size_t n_ids,
                               std::vector<WallContactList>& lists, const PassContext& ctx,
                               Vec3* wall_force, Vec3* wall_torque, std::int64_t* wall_contacts);

// Grain-mesh contacts of one mesh wall over its candidate list; as WallPass.
using MeshPass = PassStats (*)(Particles& grains, const Wall& wall, MeshContactList& list,
                               const PassContext& ctx, Vec3& wall_force, Vec3& wall_torque);

// Grain-wall contacts of one group of walls acting as one surface (walls/wall_groups.hpp) over
// its candidate list: adds each member's force and torque to wall_force[w], wall_torque[w]
// (indexed by wall), records carry their member's wall index; otherwise as WallPass.
using GroupPass = PassStats (*)(Particles& grains, const std::vector<Wall>& walls,
                                const WallGroup& group, GroupContactList& list,
                                const PassContext& ctx, Vec3* wall_force, Vec3* wall_torque);

// The passes for a pair table: compiled for its sub-models if every pair has the same ones and
// they are among the compiled combinations (force_passes.cpp), else choosing per pair.
PairPass pair_pass_for(const std::vector<PairParams>& table);
WallPass wall_pass_for(const std::vector<PairParams>& table);
MeshPass mesh_pass_for(const std::vector<PairParams>& table);
GroupPass group_pass_for(const std::vector<PairParams>& table);
bool compiled_combination(const std::vector<PairParams>& table);

// How the grain-grain pass computes its contacts: `kAuto` side by side for the laws the batched
// kernel serves (granular/contact_batch.hpp: Hooke, linear history, no or sds rolling, no
// twisting or cohesion; with AVX2 where the CPU has it), one at a time for the others; `kScalar`
// one at a time always; `kBatchedGeneric` side by side without AVX2. All give the same results
// bit for bit; the choice is process-wide, for tests and benchmarks (`regolith bench
// --scalar-pairs`).
enum class PairKernel { kAuto, kScalar, kBatchedGeneric };
void set_pair_kernel(PairKernel k);
// "batched, AVX2", "batched" or "scalar": what the pass for `table` uses.
std::string pair_kernel_name(const std::vector<PairParams>& table);

}  // namespace regolith
