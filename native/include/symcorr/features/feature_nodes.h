#pragma once
/// \file feature_nodes.h
/// \brief Feature nodes: the skeleton nodes that take part in the correspondence.
/// \ingroup features
///
/// Feature nodes are the junction and end nodes of a skeleton (thesis 3.1),
/// plus nodes promoted later by the structure diagnosis (critical connected
/// nodes, gluing points). Each carries a representative surface vertex, an
/// index into the input file's vertices: for an end node the tip of its
/// terminal link's surface region (the vertex farthest from the junction the
/// link hangs from — MCF end nodes sit inside the tip, so the end node's own
/// vertices may stop short of it), for a junction the mesh vertex closest to
/// the node.

#include <vector>

#include "symcorr/core/mesh.h"
#include "symcorr/features/skeleton_links.h"
#include "symcorr/skeleton/skeleton.h"

namespace symcorr {

/// One feature node.
struct FeatureNode {
  int node = -1;             ///< skeleton node id
  NodeKind kind = NodeKind::End;  ///< kind of the node (a promoted regular node keeps Regular)
  int surface_vertex = -1;   ///< representative input vertex (file order)
};

/// \brief Junction and end nodes of `skel`, in node order, with their surface vertices.
/// \throw InvalidInputError when the skeleton does not match the mesh (vertex map size).
std::vector<FeatureNode> find_feature_nodes(const Skeleton& skel, const TriangleMesh& mesh);

/// \brief Representative surface vertex of skeleton node `node` (see the file comment).
int feature_surface_vertex(const Skeleton& skel, const TriangleMesh& mesh, int node);

}  // namespace symcorr
