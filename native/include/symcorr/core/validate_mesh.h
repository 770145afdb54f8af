#pragma once
/// \file validate_mesh.h
/// \brief Input validation and a topology report for triangle meshes.
/// \ingroup io

#include <string>
#include <vector>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// What `validate_mesh` found. Problems that can be worked around are counted
/// here; problems that cannot raise `InvalidInputError`.
struct MeshReport {
  int n_vertices = 0;              ///< #V
  int n_faces = 0;                 ///< #F
  int n_degenerate_faces = 0;      ///< faces with a repeated index or (near-)zero area
  int n_unreferenced_vertices = 0; ///< vertices used by no non-degenerate face
  int n_components = 0;            ///< face-connected components (through shared vertices)
  int n_boundary_edges = 0;        ///< edges used by exactly one face
  int n_nonmanifold_edges = 0;     ///< edges used by three or more faces
  double bbox_diagonal = 0.0;      ///< bounding-box diagonal of referenced vertices
  double area = 0.0;               ///< total area

  bool is_closed() const { return n_boundary_edges == 0; }
  bool is_edge_manifold() const { return n_nonmanifold_edges == 0; }
  /// One line for logs.
  std::string summary() const;
};

/// \brief Check that `mesh` can be processed and describe its topology.
/// \throw InvalidInputError with a specific message when the mesh has no
/// vertices, no faces, a non-finite coordinate, a face index out of range, or
/// only degenerate faces.
MeshReport validate_mesh(const TriangleMesh& mesh);

/// True when face `f` has a repeated index or area below `eps_area`.
bool is_degenerate_face(const TriangleMesh& mesh, int f, double eps_area);

/// Relative area tolerance below which a face counts as degenerate
/// (times the squared bounding-box diagonal).
constexpr double kDegenerateAreaTolerance = 1e-14;

}  // namespace symcorr
