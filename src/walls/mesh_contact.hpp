// Grain-mesh contact geometry. A mesh wall keeps its triangles in its own frame with the
// connectivity a contact needs (the triangle across each edge, the triangles around each vertex,
// each edge classified flat, convex or concave) and an FCL bounding-volume hierarchy that culls
// the triangles near a grain. FCL only culls: FCL's own sphere-mesh contacts come one per touched
// triangle (docs/design.md), which would multiply the force where triangles meet. The contacts
// themselves come from the closest feature (face, edge, vertex) of each candidate triangle,
// kept only where the distance to the surface has a local minimum and merged where several
// triangles report the same point, so a grain on a flat or smoothly curved tessellated surface
// feels exactly one contact, as on the analytic surface.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/types.hpp"
#include "granular/contact_law.hpp"
#include "walls/mesh.hpp"

namespace regolith {

enum class EdgeClass : std::uint8_t { kBoundary, kFlat, kConvex, kConcave };

struct MeshBvh;  // FCL's hierarchy, hidden here so only mesh_contact.cpp includes FCL

struct MeshGeometry {
  TriangleMesh mesh;                                   // vertices in the wall frame (m)
  std::vector<Vec3> normal;                            // (n_t) unit, outward (counter-clockwise)
  std::vector<std::array<std::int32_t, 3>> neighbour;  // (n_t) across edge k = (v_k, v_k+1);
                                                       // -1 on a boundary
  std::vector<std::array<EdgeClass, 3>> edge_class;    // (n_t)
  std::vector<std::uint32_t> vertex_start, vertex_triangles;  // CSR: triangles around a vertex
  bool closed = false;                                        // every edge shared by two triangles
  // Which side of the faces grains live on: +1 outside only (the default for a closed mesh, a
  // solid), -1 inside only (a closed container), 0 both (the default for an open mesh, a plate).
  int grain_side = 0;
  Vec3 centre = Vec3::Zero();  // of the bounding sphere, wall frame
  double radius = 0;           // m, bounding sphere
  std::shared_ptr<const MeshBvh> bvh;
};

// Builds connectivity, edge classes and the hierarchy. A flat edge is one whose two triangles'
// normals agree to 1e-9 rad; otherwise the neighbour's far vertex below (above) this triangle's
// plane makes it convex (concave), seen from the +normal side. The contact rule needs only the
// connectivity, whichever side the grain is on: seen from the grain, an edge point of a concave
// edge is never a local minimum (its faces come closer), and one of a convex edge is exactly
// when both faces agree on it; the classes are kept for diagnostics and tests.
// grain_side: +1, -1, 0 as MeshGeometry::grain_side, or 2 for the default (+1 if closed, else 0).
std::shared_ptr<const MeshGeometry> build_mesh_geometry(TriangleMesh mesh, int grain_side = 2);

// Triangles within `reach` of the point x (wall frame), by FCL sphere-triangle tests through the
// hierarchy; appended to `out` in ascending order. Safe to call from several threads.
void mesh_candidates(const MeshGeometry& g, const Vec3& x, double reach,
                     std::vector<std::uint32_t>& out);

// One contact of a sphere with a mesh, in the wall frame.
struct MeshContactPoint {
  Vec3 point;       // m, closest surface point
  Vec3 normal;      // unit, from the sphere's centre towards the surface
  double distance;  // m, from the centre to the surface (negative: the centre crossed it)
};

// Closest point of the whole surface to x, visiting every triangle (for set-up checks and
// diagnostics). The distance is unsigned.
MeshContactPoint mesh_closest_point(const MeshGeometry& g, const Vec3& x);

// Whether x lies inside a closed mesh: the winding number (sum of the solid angles of the
// triangles seen from x, Van Oosterom & Strackee 1983, IEEE Trans. Biomed. Eng. 30:125, over
// 4 pi) exceeds 1/2. Visits every triangle inside the mesh's bounding box test.
bool mesh_contains(const MeshGeometry& g, const Vec3& x);

constexpr int kMaxMeshContacts = 4;  // distinct contacts of one grain with one mesh

// Contacts of a sphere (centre x, radius r, wall frame) with the candidate triangles
// cand[0..n): every point of the surface within r where the distance is locally minimal,
// each once. Returns how many were written to out (at most kMaxMeshContacts, the deepest kept).
// A centre that has crossed a face of a one-sided mesh (and touches nothing from the grains'
// side) gives one contact with a negative distance, as a one-sided analytic wall does.
int mesh_contacts(const MeshGeometry& g, const Vec3& x, double r, const std::uint32_t* cand,
                  std::size_t n, MeshContactPoint* out);

// Grain-mesh candidate lists with history: for each listed grain, its candidate triangles and up
// to kMaxMeshContacts contact slots. Each contact, in order, takes over the history of the free
// slot whose last normal is nearest its own (within 60 degrees), so a grain sliding from one
// triangle to the next, or round a convex edge, keeps its tangential and rolling springs.
struct MeshContactSlot {
  Vec3 normal = Vec3::Zero();  // wall frame, last step; zero = free slot
  ContactHistory history;
};

struct MeshContactList {
  std::vector<std::uint32_t> grain;                                  // (k) grain slots, ascending
  std::vector<std::uint32_t> cand_start;                             // (k+1) CSR into cand
  std::vector<std::uint32_t> cand;                                   // triangle indices
  std::vector<std::array<MeshContactSlot, kMaxMeshContacts>> slots;  // (k)

  // A checkpoint's /lists/meshes/NAME (walls/wall_contacts.cpp, beside the list's rebuild).
  void serialize(StateArchive& ar);
  // Whether it is a CSR list whose indices fit a run of `grains` grains and a mesh of
  // `triangles` triangles.
  bool fits(std::size_t grains, std::size_t triangles) const;
};

}  // namespace regolith
