#pragma once
/// \file prepare_shape.h
/// \brief Per-shape preprocessing, done once and reused for every pair a shape takes part in.
/// \ingroup pipeline
///
/// `prepare_shape` runs: skeleton (extracted or given) → feature nodes →
/// symmetry detection → structure diagnosis → per-feature measures
/// (centricity, trunk distance, path lengths and radii without weak
/// connecters) → least-squares MDS per sub-skeleton → heat-method distances of
/// the feature points → intersection-configuration table → orientation frames
/// (surface normals and distance gradients at the feature points).

#include <memory>
#include <string>
#include <vector>

#include "symcorr/core/mesh.h"
#include "symcorr/core/progress.h"
#include "symcorr/core/timer.h"
#include "symcorr/diagnosis/structure_diagnosis.h"
#include "symcorr/embedding/oriented_canonical_form.h"
#include "symcorr/embedding/skeleton_embedding.h"
#include "symcorr/features/distance_profile.h"
#include "symcorr/features/feature_nodes.h"
#include "symcorr/prepared/prepared_shape.h"
#include "symcorr/skeleton/extract_skeleton.h"
#include "symcorr/symmetry/symmetry_detector.h"
#include "symcorr/voting/intersection_configuration.h"

namespace symcorr {

/// Options of `prepare_shape`.
struct PrepareOptions {
  SkeletonOptions skeleton;            ///< used when no skeleton is given
  bool use_symmetry = true;            ///< run symmetry detection (off: no pairs, no axes)
  SymmetryOptions symmetry;            ///< symmetry thresholds
  bool use_diagnosis = true;           ///< run the structure diagnosis (off: no core paths, only joint edges are weak)
  DiagnosisOptions diagnosis;          ///< diagnosis switches
  SkeletonEmbeddingOptions embedding;  ///< MDS options (the thesis uses 20 SMACOF iterations; default 100)
  ICOptions ic;                        ///< fuzzy-geodesic table options
  DistanceProfileOptions profile;      ///< sampling of the features' geodesic distance profiles
  /// Trunk distance (eq. 3.2) normalization: true (default) divides by the largest trunk distance
  /// among the features of the same core path that have a symmetric partner (the paired limbs,
  /// which both shapes share), falling back to the largest of all when none has a partner; false
  /// divides by the largest of all (thesis), which one long unpaired branch (a tail) dominates.
  bool trunk_by_paired = true;
  /// ... only when the core path dominates at least this many symmetric pairs of features; with fewer
  /// the largest of all is used. One pair is one limb's length, and a short limb then puts every other
  /// feature near 2 (SHREC ant 83 copy 1, whose symmetry found one pair). Default 2.
  int trunk_min_pairs = 2;
  CanonicalFormOptions canonical_form;  ///< options of the canonical form (32 samples)
  /// Canonical-form chirality below this |normalized det| counts as undecided (0); default 0.05.
  double orientation_min_chirality = 0.05;
  /// Canonical forms: one per mesh component with at least this × the largest component's area
  /// (`oriented_canonical_forms`); triples across components get no handedness. Default 0.1. A
  /// value above 1 keeps only the largest component: the second of two touching figures then has
  /// no handedness at all, and its left and right limbs can swap.
  double orientation_component_share = 0.1;
  ProgressCallback progress;           ///< optional progress callback
};

/// \brief Check the numeric options of the preparation (and of its skeleton extraction);
/// `prepare_shape` calls it first. \throw InvalidInputError naming the option.
void validate_options(const PrepareOptions& options);

/// \brief Prepare `mesh` for matching. When `given_skeleton` is not null it is
/// used (after `remap_skeleton_to_mesh` if its vertex map does not fit the mesh).
/// \throw InvalidInputError for unusable meshes or skeletons; never crashes.
PreparedShape prepare_shape(const TriangleMesh& mesh, const PrepareOptions& options = {},
                            const Skeleton* given_skeleton = nullptr, const std::string& name = "");

}  // namespace symcorr
