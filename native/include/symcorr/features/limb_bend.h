#pragma once
/// \file limb_bend.h
/// \brief Which side of the body a limb is on, from the way its far end bends (for the
/// orientation test, beyond the thesis).
/// \ingroup features
///
/// A foot points forward from the shin and a paw forward from the leg. Fingers curl towards the
/// palm. A limb's distal segment therefore bends in a direction fixed by the anatomy, not by the
/// pose. Take u, the direction of the segment before the end, and f, the direction of the end
/// segment. The normal u × f of the bend then points to the same side of the body on every limb of
/// a symmetric pair. Measured against r, the direction from the limb to its symmetric partner,
///
///     c = (u × f) · r / (|u| |f| |r|)   ∈ [−1, 1]
///
/// has opposite signs on the left and the right limb of a pair. It keeps its sign under rotations,
/// translations, uniform scaling and pose changes that keep the joint's bend. It flips on the
/// mirror image. A matched pair of ends whose c values have opposite signs maps a left limb onto a
/// right one.
///
/// Positions along the limb are taken at fractions of its skeleton arc length from the end: f from
/// 0.15 to the end, u from 0.45 to 0.15, r between the points at 0.8 of the two limbs. The limb
/// runs from the end feature to its first junction. Straight limbs (a hand in line with the
/// forearm) have |c| near 0 and say nothing.
///
/// Measured with ground-truth correspondences over every pair of poses of each class (FAUST, SCAPE,
/// TOSCA humans and quadrupeds: 500 matched paired ends): with |c| ≥ 0.2 in both shapes, 201 agree,
/// 2 disagree and 297 are undecided. At fractions 0.1 / 0.4 and 0.2 / 0.5 the figures are 203 / 2
/// and 179 / 0.

#include <vector>

#include "symcorr/features/feature_nodes.h"
#include "symcorr/skeleton/skeleton.h"

namespace symcorr {

/// |c| a limb needs, in both shapes, for its bend to decide a matched pair's side (the 0.2 of the
/// measurement above: a bend of at least 11.5° whose normal is within 78° of the partner direction).
constexpr double kLimbBendMinChirality = 0.2;

/// \brief c of every feature that is an end with a symmetric partner (`partner[f] >= 0`); 0 for
/// the others, and where a limb is too short to measure (fewer than 3 nodes). `partner` has one
/// entry per feature.
std::vector<double> limb_bend_chirality(const Skeleton& skeleton, const std::vector<FeatureNode>& features,
                                        const std::vector<int>& partner);

}  // namespace symcorr
