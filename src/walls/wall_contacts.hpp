// Grain-wall candidate lists with contact history: for each analytic wall, the grains within
// radius + skin of its surface at the last rebuild, sorted by grain slot.
#pragma once

#include <cstdint>
#include <vector>

#include "granular/contact_law.hpp"
#include "granular/particles.hpp"
#include "walls/mesh_contact.hpp"
#include "walls/wall.hpp"

namespace regolith {

struct WallContactList {
  std::vector<std::uint32_t> grain;     // (k) grain slots, ascending
  std::vector<ContactHistory> history;  // (k)
};

// Rebuilds the candidate lists of every mesh wall (lists[w] stays empty for other walls): the
// grains within radius + skin of some triangle, each with those triangles, history carried.
void rebuild_mesh_lists(const Particles& p, const std::vector<Wall>& walls, double skin,
                        std::vector<MeshContactList>& lists, int threads);

// Rebuilds every wall's list from the current positions and wall poses, carrying history.
void rebuild_wall_lists(const Particles& p, const std::vector<Wall>& walls, double skin,
                        std::vector<WallContactList>& lists, int threads);

}  // namespace regolith
