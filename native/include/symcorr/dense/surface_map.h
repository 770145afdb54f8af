#pragma once
/// \file surface_map.h
/// \brief Points of a surface found from an embedding of its vertices: the step that turns a
/// functional map into a map whose images are surface points (face + barycentric coordinates).
/// \ingroup dense
#include <Eigen/Core>
#include <vector>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// Images of a set of query points on one surface.
struct SurfaceMap {
  std::vector<int> vertex;  ///< per query: the surface vertex nearest the query in the embedding (-1 = none)
  std::vector<int> face;    ///< per query: the face holding the image (-1 = none)
  RowMatrixX3d barycentric; ///< per query: weights of the face's three corners (sum 1, each ≥ 0)
};

/// \brief Farthest-point samples of the mesh's vertices (Euclidean), `count` of them or every
/// vertex of a face when there are fewer. The first is the vertex farthest from the centroid of
/// the face vertices; ties go to the lower index, so the result is deterministic and does not
/// depend on the mesh's placement, rotation or scale. With `allowed` (#V, empty = all), only
/// the allowed vertices are sampled.
std::vector<int> farthest_point_samples(const TriangleMesh& mesh, int count, const std::vector<bool>& allowed = {});

/// \brief For each vertex of `mesh` (the one the samples were drawn from), the nearest sample
/// along the mesh's edges (multi-source Dijkstra; ties to the lower sample index). -1 for a
/// vertex no sample reaches (another component without samples).
std::vector<int> nearest_sample(const TriangleMesh& mesh, const std::vector<int>& samples);

/// \brief For each row of `query`, the point of `mesh` whose embedding is nearest.
///
/// `embedding` gives every vertex of `mesh` a row (same columns as `query`); inside a face the
/// embedding is interpolated linearly. The search starts at `start[q]` and descends along the
/// mesh's edges to a vertex no neighbour of which is nearer the query, then projects the query
/// onto the faces around that vertex (least squares over the triangle) and keeps the nearest.
/// A start of -1 gives -1 (no image). The queries are split over `threads` threads (0 = the
/// hardware's concurrency); the result does not depend on the split.
SurfaceMap project_to_surface(const TriangleMesh& mesh, const Eigen::Ref<const Eigen::MatrixXd>& embedding,
                              const Eigen::Ref<const Eigen::MatrixXd>& query, const std::vector<int>& start, int threads = 0);

}  // namespace symcorr
