#pragma once
/// \file topology.h
/// \brief Topology helpers on triangle soups: components, edges, boundaries.

#include <array>
#include <cstdint>
#include <vector>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// Face components: faces sharing a vertex belong to one component.
struct FaceComponents {
  std::vector<int> face_component;    ///< #F component id per face (-1 for skipped faces)
  std::vector<int> vertex_component;  ///< #V component id per vertex (-1 when unreferenced)
  int count = 0;                      ///< number of components
};

/// Components of the faces for which `keep[f]` is true (all faces when `keep` is empty).
/// Component ids are ordered by the smallest face index they contain (deterministic).
FaceComponents face_components(const TriangleMesh& mesh, const std::vector<bool>& keep = {});

/// Undirected edge (a < b) and how many faces use it.
struct EdgeUse {
  int a = 0, b = 0;
  int faces = 0;
};

/// All undirected edges of the kept faces with their face counts, sorted by (a, b).
std::vector<EdgeUse> edge_uses(const TriangleMesh& mesh, const std::vector<bool>& keep = {});

/// Vertex adjacency lists (sorted, unique) of the kept faces.
std::vector<std::vector<int>> vertex_adjacency(const TriangleMesh& mesh,
                                               const std::vector<bool>& keep = {});

}  // namespace symcorr
