#pragma once
/// \file prepared_shape.h
/// \brief The per-shape record every pair stage reads: a shape's skeleton, feature nodes, symmetry,
/// structure, per-feature measures, MDS embedding, fuzzy-geodesic table and orientation frames.
/// \ingroup prepared
///
/// It is produced by `prepare_shape` (pipeline/prepare_shape.h) once per shape and then read, never
/// changed, by the correspondence search, the weighted voting and the SA iteration for every pair
/// the shape takes part in. Keeping the record apart from the function that fills it lets those
/// stages depend on the data without depending on the pipeline that chains them.

#include <memory>
#include <string>
#include <cmath>
#include <vector>

#include "symcorr/core/mesh.h"
#include "symcorr/core/timer.h"
#include "symcorr/diagnosis/structure_diagnosis.h"
#include "symcorr/embedding/skeleton_embedding.h"
#include "symcorr/features/feature_nodes.h"
#include "symcorr/skeleton/skeleton.h"
#include "symcorr/symmetry/symmetry_detector.h"
#include "symcorr/voting/intersection_configuration.h"

namespace symcorr {

/// Everything the matcher needs about one shape. Feature-indexed arrays have #F entries.
struct PreparedShape {
  std::string name;                          ///< label (file path or object name)
  TriangleMesh mesh;                         ///< the input mesh (file vertex order)
  Skeleton skeleton;                         ///< skeleton with vertex map
  std::vector<FeatureNode> features;         ///< feature nodes (junctions, ends, promoted nodes)
  std::vector<int> feature_of_node;          ///< #N feature id of a skeleton node, -1 if not a feature
  SymmetryInfo symmetry;                     ///< symmetry detection result
  StructureInfo structure;                   ///< diagnosis result
  SkeletonEmbedding embedding;               ///< MDS positions per sub-skeleton
  std::vector<double> centricity;            ///< #F normalized centricity (within the sub-skeleton)
  std::vector<double> trunk;                 ///< #F normalized trunk distance (NaN without a dominating core)
  double core_share = 0.0;                   ///< core-path length / skeleton length (NaN without a core path)
  std::vector<int> closest_junction;         ///< #F closest junction feature (-1 if none)
  std::vector<int> partner;                  ///< #F symmetric partner feature (-1 if none)
  std::vector<int> symmetry_core;            ///< #F feature id of the node's symmetry core (-1 if none)
  std::vector<int> group;                    ///< #F group-similarity id (-1 if none)
  std::vector<int> core_feature;             ///< #F feature id of the nearest core node (-1 if none)
  Eigen::MatrixXd path_length;               ///< #F×#F skeleton distance without weak connecters / part length (inf across parts)
  Eigen::MatrixXd path_radius;               ///< #F×#F mean radius along that path / mean radius of the part
  std::vector<int> part;                     ///< #F sub-skeleton of each feature
  std::vector<double> part_share;            ///< #F skeleton length of the feature's sub-skeleton / the longest one
  /// #F × bins geodesic distance profile of each feature's surface vertex (features/distance_profile.h).
  Eigen::MatrixXd distance_profile;
  std::shared_ptr<IntersectionConfiguration> ic;  ///< fuzzy-geodesic table over the features' surface vertices
  std::vector<double> handedness;            ///< #F³ handedness of triples of orientation nodes at their geodesic centre (0 otherwise)
  std::vector<bool> orientation_node;        ///< #F feature takes part in handedness triples (ends; paired non-core junctions)
  /// #F³ chirality of the limbs' roots of triples of end features (0 otherwise), for shapes whose
  /// canonical form is undecided: det[r_a − o, r_b − o, r_c − o] / (|·||·||·|), r the skeleton node
  /// where each end's link leaves its junction (at twice the junction radius, at most half the
  /// link), o the centroid of the core nodes (of the junction features without a core); scaled
  /// and thresholded like `handedness`. Extrinsic, but the roots sit on the body, which poses move
  /// little. See `SearchOptions::orientation_roots_when_undecided`.
  std::vector<double> root_handedness;
  /// #F side of each paired end's limb from the bend of its far end (`limb_bend_chirality`,
  /// features/limb_bend.h); 0 for other features and straight limbs.
  std::vector<double> limb_bend;
  /// #F×#F row-major: +1 when two features are on the same side of the body, −1 on opposite
  /// sides, 0 unknown (`side_relations`, features/side_relation.h).
  std::vector<signed char> side_relation;
  bool canonical_form_decided = false;       ///< every canonical form of the shape is decided
  bool oriented = true;                      ///< false when the surface orientation could not be made consistent
  bool orientation_flipped = false;          ///< the mesh was inward-facing; handedness was negated
  std::vector<std::string> messages;         ///< notes (repairs, orientation, ...)
  StageTimings timings;                      ///< per-stage times (ms)

  int n_features() const { return static_cast<int>(features.size()); }
  /// `side_relation` of features a and b (0 when the table is missing or an index is out of range).
  int side(int a, int b) const {
    const int m = n_features();
    if (a < 0 || b < 0 || a >= m || b >= m || side_relation.size() != static_cast<size_t>(m) * m) return 0;
    return side_relation[static_cast<size_t>(a) * m + b];
  }
  double hand(int a, int b, int c) const {
    const int m = n_features();
    return handedness[(static_cast<size_t>(a) * m + b) * m + c];
  }
  double root_hand(int a, int b, int c) const {
    const int m = n_features();
    return root_handedness[(static_cast<size_t>(a) * m + b) * m + c];
  }
};

/// \brief Vote of one matched triple on the sides of a correspondence: +1 when the handedness of
/// feature triple (a, b, c) of `P` and of (x, y, z) of `Q` agree, −1 when they disagree, 0 when
/// either is below `confidence` in magnitude. `roots`: the limbs' roots' chirality
/// (`root_handedness`) instead of the canonical forms'. Shared by the orientation test and the
/// result's orientation support.
inline int triple_vote(const PreparedShape& P, const PreparedShape& Q, bool roots, int a, int b, int c, int x, int y,
                       int z, double confidence) {
  const double hp = roots ? P.root_hand(a, b, c) : P.hand(a, b, c);
  const double hq = roots ? Q.root_hand(x, y, z) : Q.hand(x, y, z);
  if (!(std::abs(hp) >= confidence) || !(std::abs(hq) >= confidence)) return 0;
  return (hp > 0) == (hq > 0) ? 1 : -1;
}

}  // namespace symcorr
