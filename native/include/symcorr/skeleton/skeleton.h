#pragma once
/// \file skeleton.h
/// \brief The curve-skeleton model shared by every later stage.
/// \ingroup skeleton
///
/// A skeleton is an undirected graph embedded in 3D. Each node carries a
/// position, a radius (local breadth of the shape: mean distance from the node
/// to the surface vertices mapped to it) and a kind derived from its branch
/// degree (joint edges between components do not count).
/// Loops are allowed (a genus-g shape has g independent cycles). Every input
/// vertex (file order) is mapped to one node.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// Node kind, from the node's branch degree: its edges that are not joint
/// edges (`Skeleton::edge_is_joint`). A joint edge links two components' skeletons;
/// it is not a branch of the shape, so it never turns an end into a regular node
/// or a regular node into a junction.
enum class NodeKind {
  End,       ///< branch degree 1 (or 0: an isolated node, or a node with joint edges only)
  Junction,  ///< branch degree >= 3
  Regular    ///< branch degree 2
};

/// "end" | "junction" | "regular".
const char* node_kind_name(NodeKind kind);
/// Inverse of `node_kind_name`. \throw InvalidInputError on an unknown name.
NodeKind node_kind_from_name(const std::string& name);

/// Curve skeleton of one mesh.
struct Skeleton {
  RowMatrixX3d positions;                  ///< #N×3 node positions
  Eigen::VectorXd radius;                  ///< #N local breadth (mesh units)
  std::vector<NodeKind> kind;              ///< #N node kinds (see `update_node_kinds`)
  std::vector<std::array<int, 2>> edges;   ///< undirected edges (i < j), no duplicates, no self loops
  std::vector<int> vertex_node;            ///< #V of the mesh: node of each input vertex (file order)
  std::vector<int> node_component;         ///< #N mesh component each node was extracted from (0 if unknown)
  std::vector<bool> edge_is_joint;         ///< #E true for edges added to join components' skeletons

  int n_nodes() const { return static_cast<int>(positions.rows()); }
  int n_edges() const { return static_cast<int>(edges.size()); }
};

/// Adjacency lists of the skeleton graph (sorted neighbour ids).
std::vector<std::vector<int>> skeleton_adjacency(const Skeleton& skel);

/// Adjacency lists without the joint edges (`edge_is_joint`): the branches of the skeleton.
std::vector<std::vector<int>> skeleton_branch_adjacency(const Skeleton& skel);

/// Node degrees in the whole graph (joint edges included).
std::vector<int> skeleton_degrees(const Skeleton& skel);

/// Branch degrees: node degrees without the joint edges (`edge_is_joint`).
std::vector<int> skeleton_branch_degrees(const Skeleton& skel);

/// Recompute `kind` from the branch degrees (joint edges not counted):
/// 0 or 1 = End, 2 = Regular, >= 3 = Junction.
void update_node_kinds(Skeleton& skel);

/// Number of independent cycles of the graph (E - N + connected components).
int skeleton_cycle_count(const Skeleton& skel);

/// Number of connected components of the skeleton graph.
int skeleton_component_count(const Skeleton& skel);

/// Edge length (Euclidean distance between its end nodes).
double skeleton_edge_length(const Skeleton& skel, int e);

/// \brief Check internal consistency (sizes, index ranges, finite values, no
/// duplicate or self-loop edges) against a mesh with `n_mesh_vertices` vertices
/// (pass -1 to skip the vertex map size check).
/// \throw InvalidInputError describing the first problem found.
void validate_skeleton(const Skeleton& skel, int n_mesh_vertices = -1);

/// \brief Normalize an edited skeleton: drop self loops and duplicate edges,
/// sort edge ends, fill missing per-node/per-edge arrays with defaults and
/// recompute kinds.
void normalize_skeleton(Skeleton& skel);

/// \brief Recompute the vertex→node map and radii of `skel` for `mesh` after the
/// nodes were edited. Each vertex goes to the nearest node measured as the
/// distance to the skeleton's edges (a vertex is attached to the closer end of
/// its closest edge segment); radius = mean distance of a node's vertices, and
/// nodes without vertices take the mean radius of their graph neighbours.
/// \throw InvalidInputError when the skeleton has no nodes.
void remap_skeleton_to_mesh(Skeleton& skel, const TriangleMesh& mesh);

/// \brief Local correction of the vertex→node map: each vertex may take the
/// node of a surface neighbour when that node is closer (Euclidean) than its
/// own; repeated up to `max_iterations` sweeps (one ring per sweep). Fixes
/// patches carried to a far node by decimation while never jumping across
/// surfaces that are not connected. Returns the number of vertices changed.
int refine_vertex_node_map(Skeleton& skel, const TriangleMesh& mesh, int max_iterations = 30);

/// \brief Recompute radii from the current `vertex_node` map.
void update_node_radii(Skeleton& skel, const TriangleMesh& mesh);

}  // namespace symcorr
