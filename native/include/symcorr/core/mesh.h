#pragma once
/// \file mesh.h
/// \brief `TriangleMesh`: the project's plain mesh type (vertex and face arrays).
///
/// Vertex row *i* is the *i*-th vertex of the input file: every index that
/// symcorr reports refers to this numbering. Polygons are triangulated on
/// reading; `face_polygon` remembers which input polygon a triangle came from.

#include <Eigen/Core>
#include <vector>

namespace symcorr {

using RowMatrixX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrixX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// A triangle soup with file-order vertices. No topology is assumed: it may be
/// open, non-manifold or made of several components.
struct TriangleMesh {
  RowMatrixX3d V;                 ///< #V×3 vertex positions, file order.
  RowMatrixX3i F;                 ///< #F×3 vertex indices (0-based).
  std::vector<int> face_polygon;  ///< #F: index of the input polygon of each triangle.

  int n_vertices() const { return static_cast<int>(V.rows()); }
  int n_faces() const { return static_cast<int>(F.rows()); }
};

/// Axis-aligned bounding-box diagonal length of the referenced vertices (0 for an empty mesh).
double bounding_box_diagonal(const TriangleMesh& mesh);

/// Total surface area (sum of triangle areas).
double surface_area(const TriangleMesh& mesh);

/// Per-face area, #F.
Eigen::VectorXd face_areas(const TriangleMesh& mesh);

/// Per-vertex area, #V: a third of each incident face (0 for unreferenced vertices).
Eigen::VectorXd vertex_areas(const TriangleMesh& mesh);

}  // namespace symcorr
