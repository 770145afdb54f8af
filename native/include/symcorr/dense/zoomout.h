#pragma once
/// \file zoomout.h
/// \brief Refinement of a point-to-point map between two surfaces by spectral up-sampling
/// (ZoomOut: S. Melzi, J. Ren, E. Rodolà, A. Sharma, P. Wonka, M. Ovsjanikov, "ZoomOut: Spectral
/// Upsampling for Efficient Shape Correspondence", ACM TOG 2019).
/// \ingroup dense
///
/// A map T from target vertices to source vertices induces the functional map
/// C = argmin ‖Φ_t C − Φ_s[T]‖ (k × k, source basis coefficients → target basis coefficients,
/// least squares over the target's samples). C in turn induces a new map: each target sample i
/// goes to the source sample j whose embedding Φ_s[j] Cᵀ is nearest Φ_t[i]. Alternating the two
/// while k grows from `start_size` to `final_size` by `step` removes the noise of the initial map
/// (it only has to be right at the lowest frequencies) and yields a map that is smooth and, on
/// near-isometric shapes, close to the truth. The work is done on `samples` farthest-point samples
/// of each surface (the paper's fast variant); the dense result is read from the final embedding
/// by `project_to_surface` (surface_map.h).
///
/// The refinement has no notion of left and right of its own: it follows the initial map at the
/// lowest frequencies, so the initial map (from the matched features) carries the sides.
#include <Eigen/Core>
#include <utility>
#include <vector>

#include "symcorr/dense/laplace_basis.h"

namespace symcorr {

/// Options of `zoomout`.
struct ZoomOutOptions {
  int start_size = 20;   ///< k at the first iteration; ≥ 1
  int final_size = 100;  ///< k at the last iteration; ≤ both bases' counts
  int step = 5;          ///< k grows by this much per iteration; ≥ 1
  /// Weight of all anchors together in the first functional-map fit, as a share of all samples'
  /// weight, falling as (start_size / k)² in later fits; 0 = anchors ignored.
  double anchor_share = 0.25;
};

/// Result of `zoomout`: the final functional map and the sample-level maps it induces.
struct ZoomOutResult {
  Eigen::MatrixXd functional_map;  ///< final_size × final_size, C (source coefficients → target coefficients)
  std::vector<int> to_source;      ///< per target sample: index (into the source samples) of its image
  std::vector<int> to_target;      ///< per source sample: index (into the target samples) of its image
  int iterations = 0;              ///< number of (functional map, point map) rounds done
};

/// \brief Refine the map `initial` (#target_samples source vertex ids, the image of each target
/// sample) by ZoomOut on the given samples of each surface.
/// @param source_samples, target_samples  vertex ids of the samples (non-empty, distinct, in range)
/// \throw InvalidInputError on sizes out of range or ids out of range.
/// @param anchors  (source vertex, target vertex) pairs known to correspond (the matched features):
///                 extra rows of every least-squares fit, together weighing `anchor_share` of the
///                 samples at k = start_size and less at higher k (they are exact only to a
///                 feature's size), so the low frequencies, where the sides are decided, cannot
///                 drift away from the correspondence's decisions.
ZoomOutResult zoomout(const LaplaceBasis& source, const std::vector<int>& source_samples, const LaplaceBasis& target,
                      const std::vector<int>& target_samples, const std::vector<int>& initial,
                      const ZoomOutOptions& options = {}, const std::vector<std::pair<int, int>>& anchors = {});

/// \brief For every row of `query`, the index of the nearest row of `data` (Euclidean, brute force
/// in blocks; ties to the lower index). Both matrices have the same number of columns.
std::vector<int> nearest_rows_brute_force(const Eigen::MatrixXd& data, const Eigen::MatrixXd& query);

}  // namespace symcorr
