#pragma once
/// \file side_relation.h
/// \brief Which features are on the same side of the body as which (for the orientation test,
/// beyond the thesis).
/// \ingroup features
///
/// A bilaterally symmetric body has one left–right direction, shared by all of its symmetric
/// pairs: the left hand, the left foot and the left ear are on the same side, and the fingers of
/// the left hand are on the left hand's side. The relation of two features a, b is +1 (same side),
/// −1 (opposite sides) or 0 (not known), from two measures:
///
/// - **Two paired features** (different pairs). For a feature f with partner f', take the
///   skeleton's shortest path from f to f' (through the body) and the points at 1/4 and 3/4 of its
///   arc length (about the elbows of two hands, the knees of two feet): l(f) = x(1/4) − x(3/4), so
///   l(f') = −l(f). The relation is the sign of cos(l(a), l(b)) when |cos| ≥ `kLateralMinCosine`.
///   Mid-limb points are used because they stay beside the body when hands and feet move: the
///   hands may cross, the elbows and knees rarely pass the body's middle plane. Measured with
///   ground-truth correspondences over every pair of poses of each class (FAUST, SCAPE, TOSCA
///   humans and quadrupeds: 536 relations between two matched pairs): with |cos| ≥ 0.5 in both
///   shapes, 458 keep their sign, 0 change it and 78 are undecided (at 0.3: 464 / 6 / 66; with the
///   points at 0.15 / 0.85 or 0.35 / 0.65 of the path, 442 / 12 and 420 / 0).
/// - **A feature a without partner and a paired feature b** (partner b'): the skeleton's graph
///   distances give s = (d(a, b') − d(a, b)) / d(b, b'); the relation is the sign of s when
///   |s| ≥ `kGeodesicSideMin` — a finger is on the side of its hand, whatever the pose, since
///   graph distances do not change with it. Features near the middle (the head, the tail) get 0.
/// - A feature and its own partner: −1. Two features without partners: 0.
///
/// The relation is the same in a shape and in its mirror image. It therefore links the features'
/// sides to one another; something else (the limbs' bends, features/limb_bend.h) decides which
/// side is which (search/side_consistency.h).

#include <Eigen/Core>
#include <vector>

#include "symcorr/features/feature_nodes.h"
#include "symcorr/skeleton/skeleton.h"

namespace symcorr {

/// |cos(l(a), l(b))| needed for two pairs' relation (the 0.5 of the measurement above).
constexpr double kLateralMinCosine = 0.5;
/// |s| needed for an unpaired feature's relation to a pair: nearer one partner than the other by
/// at least half their distance.
constexpr double kGeodesicSideMin = 0.5;

/// \brief l(f) of every feature with a symmetric partner (`partner[f] >= 0`), as a row of a #F×3
/// matrix; zero rows for the others and for partners the skeleton does not connect.
Eigen::MatrixX3d lateral_directions(const Skeleton& skeleton, const std::vector<FeatureNode>& features,
                                    const std::vector<int>& partner);

/// \brief Fill unknown relations that follow from known ones, in place (`r` row-major #F×#F).
/// Within each group of features linked by known relations, every feature gets a side label ±1
/// by a breadth-first walk from the group's smallest feature, and each unknown relation becomes
/// the product of the two labels. A group whose known relations contradict each other (no
/// labelling satisfies them all) keeps only its known relations. A table of another size is left
/// alone.
void close_side_relations(std::vector<signed char>& r, int F);

/// \brief The relation of every two features, row-major #F×#F (symmetric, 0 on the diagonal),
/// closed by `close_side_relations`.
/// `partner` holds the pairs of one reflection (the body's main symmetry axis), −1 elsewhere.
std::vector<signed char> side_relations(const Skeleton& skeleton, const std::vector<FeatureNode>& features,
                                        const std::vector<int>& partner);

}  // namespace symcorr
