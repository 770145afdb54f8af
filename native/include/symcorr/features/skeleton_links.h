#pragma once
/// \file skeleton_links.h
/// \brief Links: the skeleton paths between consecutive feature nodes.
/// \ingroup features
///
/// A link starts at a feature node, runs through regular nodes only and stops
/// at the next feature node. Every skeleton edge belongs to exactly one link.
/// A loop of regular nodes hanging from one junction gives a link whose two
/// ends are that junction.

#include <vector>

#include "symcorr/skeleton/skeleton.h"

namespace symcorr {

/// One link.
struct SkeletonLink {
  int from = -1;              ///< feature node at the start
  int to = -1;                ///< feature node at the end (may equal `from` for a loop)
  std::vector<int> nodes;     ///< node sequence from `from` to `to`, both included
  std::vector<int> edges;     ///< skeleton edge ids along the link (nodes.size() - 1)
  std::vector<double> arc;    ///< arc length from `from` at each node
  double length = 0.0;        ///< total arc length
  bool central() const { return from != to; }
};

/// \brief All links of `skel`; `is_feature` (#N) marks the nodes where links stop.
/// Links are listed in a deterministic order (by start node, then first edge id).
std::vector<SkeletonLink> skeleton_links(const Skeleton& skel, const std::vector<bool>& is_feature);

/// Reverse of `link` (from/to swapped, arc lengths measured from the new start).
SkeletonLink reversed_link(const SkeletonLink& link);

}  // namespace symcorr
