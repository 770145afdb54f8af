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

/// Rule for *tip junctions*: junctions that end a limb. All of the junction's links but one
/// lead to end nodes and each of those is shorter than `stub_factor` × the junction's radius (the
/// fingers or claws of a hand that the skeleton resolved as short spurs), and the one other link
/// (the limb) is at least `limb_factor` × the radius long. The same hand is often a single end
/// node on another mesh of the class.
struct TipJunctionRule {
  double stub_factor = 1.5;  ///< end links shorter than this × the junction radius are stubs; 0 = no tip junctions
  double limb_factor = 3.0;  ///< the limb is at least this × the junction radius long
};

/// \brief Per skeleton node: whether it is a tip junction under `rule`. `links` are the
/// skeleton's links (skeleton_links.h); `is_end` (#N) marks the nodes that count as ends.
std::vector<bool> tip_junction_nodes(const Skeleton& skel, const std::vector<SkeletonLink>& links,
                                     const std::vector<bool>& is_end, const TipJunctionRule& rule);

/// \brief Per feature: whether it is a junction feature and a tip junction under `rule`, ends
/// being the end features (`tip_junction_nodes`). The search lets a tip junction match an end.
std::vector<bool> find_tip_junctions(const Skeleton& skel, const std::vector<FeatureNode>& features,
                                     const std::vector<SkeletonLink>& links, const TipJunctionRule& rule);

/// \brief Representative surface vertex of skeleton node `node` (see the file comment).
int feature_surface_vertex(const Skeleton& skel, const TriangleMesh& mesh, int node);

}  // namespace symcorr
