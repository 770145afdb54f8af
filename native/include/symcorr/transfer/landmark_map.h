#pragma once
/// \file landmark_map.h
/// \brief Dense vertex map between two meshes from a few corresponding
/// landmark vertices (the matched feature nodes' surface vertices).
///
/// Each vertex gets a descriptor: its heat-method geodesic distances to the
/// landmarks of its mesh, divided by sqrt(area) of that mesh, and orientation
/// columns. A target vertex maps to the source vertex with the nearest descriptor
/// (k-d tree, nanoflann). With landmarks spread over the shape (ends and junctions
/// on both sides of a symmetric body) the distances tell left from right and limb
/// from limb, but not the front of a torso from its back, which lie at the same
/// distances from hands, feet and head. The orientation columns do: for each
/// landmark i and the landmark j farthest from it (on both meshes together), the outward
/// normal's component of ĝ_i × ĝ_j, the cross product of the unit gradients of
/// the two distance functions (in [−1, 1]; opposite on the front and the back, and
/// unchanged by a bending of the surface). Outward is decided per connected
/// component by the sign of its enclosed volume. The block is weighted by
/// 0.1·sqrt(k / P) for k landmarks and P pairs. This map is what the Blender
/// add-on transfers with, and the start of the refined map (dense/dense_map.h).
/// Not part of the thesis.
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "symcorr/core/mesh.h"
#include "symcorr/geodesics/heat_method.h"

namespace symcorr {

/// Options of `landmark_vertex_map`.
struct LandmarkMapOptions {
  int min_landmarks = 3;  ///< fewer landmark pairs cannot place a vertex: InvalidInputError
};

/// Result of `landmark_vertex_map`.
struct LandmarkMap {
  Eigen::VectorXi source_vertex;  ///< #V_target: source vertex of each target vertex
  Eigen::VectorXd residual;       ///< #V_target: descriptor distance (0 = exact, in sqrt(area) units)
};

/// \brief Map every target vertex to a source vertex.
/// @param pairs  (source vertex, target vertex) landmark pairs; duplicates are dropped.
/// \throw InvalidInputError for fewer than `min_landmarks` pairs or out-of-range vertices.
LandmarkMap landmark_vertex_map(const TriangleMesh& source, const TriangleMesh& target,
                                const std::vector<std::pair<int, int>>& pairs,
                                const LandmarkMapOptions& options = {});

/// Both directions of `landmark_vertex_map` from one set of descriptors (the heat-method
/// solves, the expensive part, are done once per mesh).
struct LandmarkMaps {
  LandmarkMap to_source;  ///< #V_target: source vertex of each target vertex
  LandmarkMap to_target;  ///< #V_source: target vertex of each source vertex (`source_vertex` holds target ids)
};

/// \brief `landmark_vertex_map` in both directions; same checks and errors.
LandmarkMaps landmark_vertex_maps(const TriangleMesh& source, const TriangleMesh& target,
                                  const std::vector<std::pair<int, int>>& pairs,
                                  const LandmarkMapOptions& options = {});

/// \brief `landmark_vertex_maps` with each mesh's heat-method solver already built (its
/// factorisations are per mesh; only the landmarks change from pair to pair).
LandmarkMaps landmark_vertex_maps(const TriangleMesh& source, const HeatMethodSolver& source_solver,
                                  const TriangleMesh& target, const HeatMethodSolver& target_solver,
                                  const std::vector<std::pair<int, int>>& pairs,
                                  const LandmarkMapOptions& options = {});

}  // namespace symcorr
