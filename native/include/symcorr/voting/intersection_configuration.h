#pragma once
/// \file intersection_configuration.h
/// \brief Fuzzy-geodesic intersection configurations (Sun, Chen, Funkhouser,
/// "Fuzzy geodesics and consistent sparse correspondences", SGP 2010) and the
/// intersection-configuration distance (ICD) used to score candidate
/// correspondences (thesis §3.4.2, Definitions 3.1–3.4).
/// \ingroup voting
///
/// **Definitions.** For surface points p, q and a width σ > 0 the fuzzy
/// geodesic is G_{p,q}(x) = exp(−(d(x,p) + d(x,q) − d(p,q)) / σ); it is 1 on
/// the shortest paths from p to q and decays with the "excess length" of the
/// detour through x. The intersection of two fuzzy geodesics is their
/// pointwise product I^{u,v}_{p,q} = G_{p,q}·G_{u,v}. For m points s_0..s_{m−1}
/// the intersection configuration is IC(i,j,k,l) = ‖I^{s_k,s_l}_{s_i,s_j}‖_p =
/// (∫ (G_{ij} G_{kl})^p dA)^{1/p}, and for a correspondence h the ICD is
/// Σ |IC_S(i,j,k,l) − IC_{h(S)}(h(i),h(j),h(k),h(l))|.
///
/// **Choices made here (and why).**
/// - *Scale invariance.* Distances are divided by sqrt(A) and areas by A
///   (A = total surface area), σ = `sigma_ratio`·sqrt(A). A shape scaled by any
///   factor (and rigidly moved) gives the same table up to rounding.
/// - *d(p,q)* is taken as min over vertices x of d(x,p) + d(x,q) computed from
///   the caller's distance columns (vertices with zero area excluded). This is
///   the discrete counterpart of the continuous identity (attained on the
///   geodesic), needs no vertex ids of the points, is symmetric in (p,q) even
///   though heat-method columns are not exactly symmetric, and makes the excess
///   ≥ 0 everywhere, so 0 ≤ G ≤ 1 with max G = 1.
/// - *Degenerate pairs (i == j).* The formula is used as is: d(p,p) = 0 and
///   G_{p,p}(x) = exp(−2 d(x,p)/σ), a fuzzy ball of radius ~σ/2 around p. So
///   IC(i,i,k,l) measures how close s_i lies to the geodesic s_k–s_l (e.g. a
///   junction between two limb tips), IC(i,i,k,k) is the overlap of two balls
///   (≈ 0 unless the points are within a few σ), IC(i,j,i,j) is the
///   "mass" of the rope s_i–s_j itself. These entries are stored; whether the
///   ICD sums include them is `ICOptions::include_degenerate` (default true:
///   they carry the point-on-geodesic cue and measured discrimination is
///   slightly better with them).
/// - *Infinite distances* (points in another component, unreferenced
///   vertices): G_{p,q}(x) = 0 wherever d(x,p) or d(x,q) is +∞, and G_{p,q} ≡ 0
///   when p and q are not connected (d(p,q) = +∞). No NaN is produced.
/// - *Norm exponent* `p`: default 2 (see `ICOptions::p`).
/// - *Quadrature.* Integrals are Σ_x w_x f(x) over vertices with lumped
///   barycentric areas w_x (one third of the incident face areas), or, on
///   large meshes, over a deterministic area-weighted subsample (see
///   `ICOptions::max_samples`). All entries are then one Gram matrix
///   K = Hᵀ·diag(w)·H with H(x, pair) = G_pair(x)^p, computed with a dense
///   symmetric rank update (BLAS-3 speed), and IC = K^{1/p}. A sparse
///   per-pair "band" list (vertices where G > cutoff) was considered and
///   rejected: the bands are not narrow. On TOSCA cat0 with its 21 landmarks,
///   G > 1e-3 holds for 25 % / 35 % / 68 % of all (vertex, pair) values at
///   σ = 0.03 / 0.05 / 0.1·sqrt(A), so sparse products would be slower than
///   the dense rank update on a few thousand samples. Values of G^p below
///   e^−700 are flushed to 0.
///
/// **Storage.** Unordered point pairs {i,j} (i ≤ j, diagonal included) are
/// numbered pair(i,j) = j(j+1)/2 + i (P = m(m+1)/2 pairs); the table stores
/// each unordered pair of pairs {a,b} once, packed lower-triangular:
/// entry(a,b) = max(a,b)(max(a,b)+1)/2 + min(a,b), P(P+1)/2 doubles
/// (22 155 for m = 20, 108 345 for m = 30). This realizes all three
/// symmetries (i,j)↔(j,i), (k,l)↔(l,k), (ij)↔(kl).

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// Options of `IntersectionConfiguration`.
struct ICOptions {
  /// σ = sigma_ratio·sqrt(total area); must be > 0 and finite. Default 0.1, chosen on 10 TOSCA
  /// pairs with landmark ground truth (5 pose pairs, 5 cross-class pairs) by how often the true
  /// partner of a landmark gets the smallest ICD increment: given 4 random correct anchors the
  /// rate rises 0.75 / 0.80 / 0.84 / 0.86 / 0.87 / 0.88 for σ = 0.02 / 0.03 / 0.05 / 0.1 / 0.15 /
  /// 0.2 (well-separated landmarks, 3 anchors: 0.83 / 0.88 / 0.92 / 0.94 / 0.95 / 0.96), while
  /// with all other landmarks as anchors it slowly falls (0.976 at 0.02, 0.965 at 0.1, 0.952 at
  /// 0.2). Thin ropes (≤ 0.03) are at the scale of the heat-method error and of pose-induced
  /// distance changes; very wide ones (≥ 0.2) blur neighbouring ropes into distance blobs.
  /// 0.1 sits at the knee. Details in the implementation file.
  double sigma_ratio = 0.1;
  /// Norm exponent p ≥ 1 (finite). Default 2: larger p weights the peak of an intersection
  /// (whether and how squarely two ropes cross) more than p = 1, which mostly measures overlap
  /// area and is dominated by long shared stretches of ropes. Measured (same protocol as σ, 4
  /// anchors, σ = 0.05 / 0.08 / 0.12): p = 1 0.81 / 0.83 / 0.84, p = 2 0.84 / 0.85 / 0.87,
  /// p = 4 0.83 / 0.86 / 0.87: p = 2 is as good as any and the plain L² norm.
  double p = 2.0;
  /// Upper bound on the number of quadrature samples (≥ 0). When the mesh has more vertices with
  /// positive area, vertices are grouped into equal-area surface patches (deterministic Dijkstra
  /// region growing on the edge graph, at most `max_samples` of them plus tiny components, in
  /// practice ~0.8·max_samples), each represented by its vertex nearest to the patch's
  /// area-weighted centroid, weighted by the patch area. The grouping depends on connectivity,
  /// edge lengths and areas only, rounded to fixed point, so a moved, rotated or scaled copy of
  /// the mesh gets the same samples. 0 = always use every vertex (the dense reference).
  /// Default 6000: table entries within ~0.2–0.5 % of the largest entry of the dense values and an
  /// ICD against the dense table ~1 % of the ICD of a true pose change (tests, TOSCA), and
  /// preparation ≤ ~0.1 s for m ≤ 30 on 50k vertices.
  int max_samples = 6000;
  /// Whether the ICD sums include quadruples with i == j or k == l (see the file comment); the
  /// table holds them either way. Default true: measured +1 % top-1 rate (σ = 0.1, 4 anchors:
  /// 0.862 vs 0.852). Both tables of an ICD call must agree on this.
  bool include_degenerate = true;
};

/// \brief Intersection configuration of m surface points on one shape.
///
/// Built once per shape: preparation is O(#V·m²) for validation and d(p,q), O(#V log #V)
/// for the patches, O(S·P²) for the Gram matrix (S = samples, P = m(m+1)/2). Measured on a
/// 52k-vertex TOSCA mesh, one core, default options: 15–35 / 35–70 / 90–175 ms for m = 10 / 20 /
/// 30 (quiet vs loaded shared machine)
/// (the distance columns themselves, from `HeatMethodSolver`, cost more). At most 64 points
/// (memory ~m⁴/8 doubles). Then immutable: all members `const` and thread-safe.
class IntersectionConfiguration {
 public:
  /// \brief Build the table.
  /// @param mesh       triangle mesh (vertex areas, edge graph for the subsample).
  /// @param distances  #V×m geodesic distances in mesh units; column i is the distance field of
  ///                   point s_i (e.g. `HeatMethodSolver::distances(point_vertices)`). Entries
  ///                   must be ≥ 0 or +∞ (unreachable). Column blocks (`D.leftCols(k)`,
  ///                   `D.middleCols(..)`) are read without a copy.
  /// @param opts       options.
  /// \throw InvalidInputError when the mesh has no faces, a face index is out of range, a vertex
  ///        coordinate is not finite, the total area is not positive, `distances` has not #V rows
  ///        or has no column or more than 64, an entry is NaN, negative or −∞, or an option is
  ///        out of range.
  IntersectionConfiguration(const TriangleMesh& mesh, const Eigen::Ref<const Eigen::MatrixXd>& distances,
                            const ICOptions& opts = {});

  /// Number of points m.
  int size() const { return m_; }
  /// \brief IC(i,j,k,l) = ‖G_{s_i,s_j}·G_{s_k,s_l}‖_p (area-normalized, dimensionless).
  /// \throw InvalidInputError when an index is out of [0, m).
  double operator()(int i, int j, int k, int l) const;
  /// Same without the range check (indices must be valid).
  double at_unchecked(int i, int j, int k, int l) const {
    return table_[entry_index(pair_index(i, j), pair_index(k, l))];
  }

  /// Normalized geodesic distance d(s_i, s_j)/sqrt(A) as used in the fuzzy geodesics
  /// (min over vertices of the two columns' sum); +∞ when not connected.
  /// \throw InvalidInputError when an index is out of range.
  double point_distance(int i, int j) const;
  /// σ in mesh units (sigma_ratio·sqrt(A)).
  double sigma() const { return sigma_; }
  /// Total surface area A (mesh units²).
  double area() const { return area_; }
  /// Number of quadrature samples used (vertices with positive area when not subsampled).
  int n_samples() const { return n_samples_; }
  /// The options in use.
  const ICOptions& options() const { return opts_; }
  /// Packed table (see the file comment), P(P+1)/2 entries.
  const std::vector<double>& table() const { return table_; }

  /// The table's whole state, for storing it (the prepared-shape cache) and `restore`.
  struct Parts {
    ICOptions options;
    int points = 0;                      ///< m
    int samples = 0;                     ///< quadrature samples used
    double area = 0.0, sigma = 0.0;      ///< A and σ (mesh units)
    std::vector<double> pair_distances;  ///< m(m+1)/2 normalized point distances
    std::vector<double> table;           ///< P(P+1)/2 entries, P = m(m+1)/2
  };
  Parts parts() const;
  /// \brief The table `parts` was taken from. \throw InvalidInputError when the sizes do not fit
  /// together or a value is not finite where it must be.
  static IntersectionConfiguration restore(Parts parts);

  /// Index of the unordered pair {i,j}: max(i,j)(max(i,j)+1)/2 + min(i,j).
  static int pair_index(int i, int j) {
    const int lo = i < j ? i : j, hi = i < j ? j : i;
    return hi * (hi + 1) / 2 + lo;
  }
  /// Index of the unordered pair of pairs {a,b} in `table()`.
  static long long entry_index(int a, int b) {
    const long long lo = a < b ? a : b, hi = a < b ? b : a;
    return hi * (hi + 1) / 2 + lo;
  }

 private:
  IntersectionConfiguration() = default;
  ICOptions opts_;
  int m_ = 0;
  int n_samples_ = 0;
  double area_ = 0.0, sigma_ = 0.0;
  std::vector<double> pair_dist_;  // P normalized d(s_i,s_j), packed by pair_index
  std::vector<double> table_;      // P(P+1)/2 entries
};

/// \brief Intersection-configuration distance of a partial correspondence.
///
/// `matches` holds (source point index, target point index) pairs. The sum runs over all
/// **ordered** quadruples (a,b,c,d) of positions in `matches` — literally Definition 3.4 —
/// of |IC_S(s_a,s_b,s_c,s_d) − IC_T(t_a,t_b,t_c,t_d)|, skipping a == b or c == d when
/// `include_degenerate` is false. It is evaluated over unordered classes with their
/// multiplicity (1, 2, 4 or 8), so the cost is ~n⁴/8 table look-ups (n = |matches|; 22k for
/// n = 20), ~1.3–2.5 ns each: measured ~2 µs for n = 10 and 30–55 µs for n = 20 (shared,
/// loaded machine), with no heap allocation for n ≤ 64. Repeated indices in `matches` are allowed
/// (positions are what is summed over; repeated source indices take a slightly slower path).
/// The order of `matches` does not matter. Empty `matches` → 0.
///
/// Use the raw sum (this function, `icd_increment`) inside a search over correspondences of
/// growing size: it never decreases when a match is added, so it is a valid bound for pruning.
/// Use `icd_normalized` to compare or threshold correspondences of different sizes (e.g. the
/// consistency score 1/ICD of the weighted voting).
/// \throw InvalidInputError when an index is out of range or the two tables were built with
///        different `sigma_ratio`, `p` or `include_degenerate`.
double intersection_configuration_distance(const IntersectionConfiguration& source,
                                           const IntersectionConfiguration& target,
                                           const std::vector<std::pair<int, int>>& matches);

/// \brief Mean per term: `intersection_configuration_distance` divided by the number of
/// ordered quadruples summed (n⁴, or n²(n−1)² without degenerate terms); 0 when there is none.
/// \throw InvalidInputError as `intersection_configuration_distance`.
double icd_normalized(const IntersectionConfiguration& source, const IntersectionConfiguration& target,
                      const std::vector<std::pair<int, int>>& matches);

/// \brief `icd_normalized`, stopping as soon as the partial sum (a lower bound: every term is
/// ≥ 0) exceeds `bound`: then some value > `bound` is returned, otherwise the exact value. For
/// keeping the lowest-ICD leaves of a search without computing the others in full.
/// \throw InvalidInputError as `intersection_configuration_distance`.
double icd_normalized_below(const IntersectionConfiguration& source, const IntersectionConfiguration& target,
                            const std::vector<std::pair<int, int>>& matches, double bound);

/// \brief ICD(matches_so_far ∪ {new_match}) − ICD(matches_so_far): the terms that involve the
/// new match (≥ 0), in ~n³/2 look-ups instead of ~n⁴/8 (measured ~1 µs for 10 previous
/// matches, 13–30 µs for 19). For a depth-first search. No heap allocation for n ≤ 63.
/// \throw InvalidInputError as `intersection_configuration_distance`.
double icd_increment(const IntersectionConfiguration& source, const IntersectionConfiguration& target,
                     const std::vector<std::pair<int, int>>& matches_so_far,
                     std::pair<int, int> new_match);

/// \brief `icd_increment` over the first `count` entries of `so_far` (a prefix of a search path,
/// without a copy).
double icd_increment(const IntersectionConfiguration& source, const IntersectionConfiguration& target,
                     const std::pair<int, int>* so_far, std::size_t count, std::pair<int, int> new_match);

}  // namespace symcorr
