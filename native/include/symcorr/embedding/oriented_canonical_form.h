#pragma once
/// \file oriented_canonical_form.h
/// \brief An intrinsic, pose-normalized embedding of the surface whose mirror ambiguity is
/// removed by the surface orientation (for the orientation test, beyond the thesis).
/// \ingroup embedding
///
/// Geodesic distances do not change under a mirror map, so any embedding built from them (the
/// skeleton MDS, a canonical form) is defined only up to a reflection, and intrinsic cues cannot
/// tell a left limb from a right one. An oriented surface can: a mirror map reverses the
/// orientation. This stage embeds the whole surface in R³ from geodesic distances and then
/// chooses the reflection under which the embedded surface keeps its orientation (positive
/// signed volume). Positions in that frame are pose-invariant *and* chirality-preserving, so the
/// sign of det[y_a − o, y_b − o, y_c − o] for three surface points is the same on every pose of a
/// shape and flips on its mirror image.
///
/// Steps:
/// 1. `samples` farthest-point samples by heat-method geodesics (deterministic: the first one is
///    the vertex farthest from vertex 0 in the largest component; ties to the lowest index).
/// 2. Classical MDS of their squared geodesic distances (double centring, eigenvectors of the
///    `candidate_axes` largest eigenvalues).
/// 3. Landmark MDS (de Silva & Tenenbaum 2004): every vertex of the component is placed from its
///    squared distances to the samples, y = −½ L^# (δ − mean δ).
/// 4. Axes: the two leading ones, plus the candidate axis k ≥ 3 under which the embedded mesh is
///    closest to an orientation-consistent immersion, i.e. with the largest |V_signed| / V_abs
///    (V_signed = Σ_faces det[y0, y1, y2] / 6, V_abs the same sum of absolute values). Why not
///    simply the third axis: on TOSCA humans the third axis separates arms from legs and the
///    embedded body is flat (ratio 0.00–0.02); the torso's front/back thickness is the fifth
///    axis (ratio 0.90–0.95). Quadrupeds use the third (0.97–0.99).
/// 5. The chosen axis is negated when V_signed < 0. The frame is *decided* when the ratio is at
///    least `min_volume_ratio`.
/// 6. Check forms: steps 2–5 again from the first 24, 28, 36 and 40 samples of the same sequence
///    (`check_samples`). `stable_canonical_chirality` keeps a triple's sign only when they agree.
///
/// Why: the signs of triples in these forms stay reliable where a handedness taken on the surface
/// (at a triple's geodesic centre) is arbitrary, on shapes whose shortest paths wrap a tube (a
/// human torso). An ant's thin legs can fold the embedding; its volume ratio then stays low.

#include <Eigen/Core>
#include <vector>

#include "symcorr/core/mesh.h"
#include "symcorr/geodesics/heat_method.h"

namespace symcorr {

/// Options of `oriented_canonical_form`.
struct CanonicalFormOptions {
  int samples = 32;              ///< farthest-point samples (≥ 4); default 32
  int candidate_axes = 10;       ///< eigen-directions searched for the third axis (≥ 3); default 10
  double min_volume_ratio = 0.5; ///< |V_signed| / V_abs needed to decide the reflection; default 0.5
  /// Sample counts of the check forms built from the first samples of the same farthest-point
  /// sequence (`OrientedCanonicalForm::checks`, `stable_canonical_chirality`); empty = none.
  /// Default {24, 28, 36, 40}. A few samples more or less can move a form's third axis from the
  /// body's thickness to the split of two limbs (a human's arms), and the chirality of a triple
  /// then flips; a triple keeps its sign only when the check forms agree.
  std::vector<int> check_samples = {24, 28, 36, 40};
};

/// Result of `oriented_canonical_form`.
struct OrientedCanonicalForm {
  RowMatrixX3d positions;         ///< #V×3 embedded vertices (rows of other components: the centroid)
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();  ///< area-weighted centroid of the embedded component
  std::vector<bool> in_component; ///< #V vertex belongs to the embedded component
  int component = -1;             ///< id of the embedded component (`face_components` numbering)
  std::vector<int> samples;       ///< the farthest-point samples
  int third_axis = 2;             ///< index of the eigen-direction used as the third axis
  double volume_ratio = 0.0;      ///< V_signed / V_abs after the fix (≥ 0)
  bool decided = false;           ///< volume_ratio ≥ min_volume_ratio
  std::vector<OrientedCanonicalForm> checks;  ///< forms from other sample counts (`CanonicalFormOptions::check_samples`)
};

/// \brief Build the oriented canonical form of `mesh` with the heat-method solver `heat` of the
/// same mesh (see the file comment). Never throws on a valid solver; tiny or degenerate meshes
/// give `decided == false`.
OrientedCanonicalForm oriented_canonical_form(const TriangleMesh& mesh, const HeatMethodSolver& heat,
                                              const CanonicalFormOptions& options = {});

/// \brief One oriented canonical form per connected component of `mesh` whose area is at least
/// `min_area_share` × the largest component's, largest first (the first is the form
/// `oriented_canonical_form` returns). Two figures that only touch (a composite of separate
/// meshes) each get their own frame: in the largest component's form the other's vertices all sit
/// at its centroid, so their chirality is 0 and the orientation test is silent there.
/// With `points` given, only components holding at least three of those vertices get a form (a
/// triple of them can only be decided there; a mesh of many equal pieces then costs no more than
/// its pieces with features).
std::vector<OrientedCanonicalForm> oriented_canonical_forms(const TriangleMesh& mesh, const HeatMethodSolver& heat,
                                                            const CanonicalFormOptions& options = {},
                                                            double min_area_share = 0.1,
                                                            const std::vector<int>& points = {});

/// Chirality of three embedded points: det[y_a − o, y_b − o, y_c − o] / (|y_a − o| |y_b − o| |y_c − o|)
/// in [−1, 1] (0 when a point coincides with the centroid).
double canonical_chirality(const OrientedCanonicalForm& form, int vertex_a, int vertex_b, int vertex_c);

/// \brief `canonical_chirality` in `form` when every decided check form
/// (`OrientedCanonicalForm::checks`) gives the triple the same sign; otherwise 0 (the triple's
/// handedness depends on the sampling). Undecided check forms have no say.
double stable_canonical_chirality(const OrientedCanonicalForm& form, int vertex_a, int vertex_b, int vertex_c);

}  // namespace symcorr
