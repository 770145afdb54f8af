// Fuzzy-geodesic intersection configurations and the ICD (see the header for
// the definitions and design choices).
//
// Preparation:
//  1. validate the mesh, the distance matrix and the options;
//  2. lumped barycentric vertex areas, normalized by the total area A;
//  3. U = p·D/σ (σ = sigma_ratio·sqrt(A)) and per pair {i,j}:
//     U_ij = min over positive-area vertices x of U_i(x) + U_j(x) (= p·d(s_i,s_j)/σ);
//  4. quadrature samples: all vertices with positive area, or the
//     representatives of ≤ max_samples equal-area patches (region growing);
//  5. H(x, {i,j}) = sqrt(w_x)·exp(−(U_i(x) + U_j(x) − U_ij)) = sqrt(w_x)·G_ij(x)^p,
//     K = HᵀH by blocks of 256 samples (symmetric rank update), IC = K^{1/p}.
//
// Parameter study behind the defaults (σ = 0.1·sqrt(A), p = 2, degenerate
// terms included, max_samples = 6000). Data: 10 TOSCA pairs with landmark
// ground truth, cat0–cat1, dog0–dog1, horse0–horse5, michael0–michael1,
// wolf0–wolf1 (pose changes) and wolf0–dog0, cat0–horse0, dog0–horse0,
// david0–michael0, michael0–victoria0 (different shapes), 21 or 36 landmarks,
// heat-method distances. Score = how often the true partner j = i of a
// landmark i gives the smallest icd_increment among all candidate targets:
//  A: all other landmarks correctly matched as anchors;
//  B: 4 random correct anchors, candidates = the non-anchor landmarks other
//     than the mirror partner (400 trials per pair);
//  C: as B with 3 anchors, on a subset of landmarks ≥ 0.25·sqrt(A) apart
//     (10–12 per shape; closer to skeleton feature points).
// Mean over the 10 pairs (p = 2, degenerate included):
//   σ/sqrt(A)   0.02   0.03   0.05   0.08   0.10   0.12   0.15   0.20
//   A           0.976  0.971  0.971  0.965  0.965  0.965  0.959  0.952
//   B           0.751  0.798  0.840  0.855  0.862  0.867  0.871  0.875
//   C           0.828  0.875  0.921  0.940  0.943  0.949  0.953  0.958
// p (B, σ = 0.05 / 0.08 / 0.12): p = 1 0.806 / 0.832 / 0.839,
//   p = 2 0.840 / 0.855 / 0.867, p = 4 0.828 / 0.858 / 0.874.
// Degenerate terms excluded (σ = 0.1): B 0.852, C 0.937 (included: 0.862, 0.943).
// Random full permutations have a median ICD 7× the true one at σ = 0.1
// (3× at 0.01, 9× at 0.3). Pose pairs prefer σ ≈ 0.05–0.12, different shapes
// larger σ; 0.1 is the compromise. Quadrature vs the dense table (σ = 0.1),
// max_samples 1000 / 4000 / 6000 / 12000:
//   cat0 (27.9k vertices): max |error| 1.7 / 0.53 / 0.52 / 0.36 % of the largest
//     entry; ICD(sub, dense) 2.1 / 0.9 / 1.0 / 0.8 % of the cat0–cat1 ICD;
//   michael0 (52.6k): 1.4 / 0.81 / 0.32 / 0.22 %; 2.6 / 1.5 / 1.0 / 0.6 % of the
//     michael0–michael1 ICD.

#include "symcorr/voting/intersection_configuration.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include "symcorr/core/exceptions.h"
#include "icd_terms.h"

namespace symcorr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxPoints = 64;          // table memory ~ m⁴/8 doubles (+ the P×P Gram matrix)
constexpr double kMinExponent = -700.0;  // exp below this is flushed to 0
constexpr int kSampleBlock = 256;      // samples per rank update (H block stays in cache)

[[noreturn]] void fail(const std::string& msg) { throw InvalidInputError("intersection configuration: " + msg); }

/// Vertex graph of the faces in compressed rows (an edge shared by two faces appears twice:
/// harmless for Dijkstra).
struct EdgeGraph {
  std::vector<int> offset;
  std::unique_ptr<int[]> target;  // not zero-filled (every slot is written)
};

EdgeGraph edge_graph(const TriangleMesh& mesh) {
  const int nv = mesh.n_vertices(), nf = mesh.n_faces();
  EdgeGraph g;
  g.offset.assign(nv + 1, 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) g.offset[mesh.F(f, k) + 1] += 2;
  for (int v = 0; v < nv; ++v) g.offset[v + 1] += g.offset[v];
  g.target.reset(new int[g.offset[nv]]);
  std::vector<int> fill(g.offset.begin(), g.offset.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      g.target[fill[a]++] = b;
      g.target[fill[b]++] = a;
    }
  return g;
}

/// Equal-area surface patches by Dijkstra region growing; returns the representative vertex
/// (nearest to the area-weighted centroid of its patch) and the patch weight (sum of `w`).
///
/// Patches grow one at a time from a seed until their area reaches tau = 1/target; the next
/// seed is taken from the unassigned frontier of the previous patches (FIFO), or, when there is
/// none (new component), the smallest unassigned vertex index. Patches that end below tau
/// (trapped between others, or a component's remainder) are then merged, in id order, into
/// their adjacent patch of smallest area; only patches without any neighbour (components of
/// area < tau) stay below tau. So there are at most `target` patches plus the number of such
/// tiny components (in practice ~0.8·target).
///
/// Everything depends only on connectivity, edge lengths and areas, and all comparisons are
/// made on integers: lengths (in units of 2⁻³²·sqrt(A)), areas (2⁻⁴⁴·A) and centroid distances
/// are rounded to fixed point first, with ties broken by vertex index. So rounding noise of a
/// rotated or scaled copy of the mesh (~1e-16 relative) cannot reorder the growth, and the
/// subsample (hence the table) is the same.
void area_patches(const TriangleMesh& mesh, const Eigen::VectorXd& w, double sqrt_area, int target,
                  std::vector<int>& rep, std::vector<double>& weight) {
  using i64 = long long;
  const int nv = mesh.n_vertices();
  const EdgeGraph g = edge_graph(mesh);
  const double len_unit = std::ldexp(1.0, 32) / sqrt_area;
  const double area_unit = std::ldexp(1.0, 44);  // w is already normalized by A
  std::vector<i64> wq(nv);
  for (int v = 0; v < nv; ++v) wq[v] = std::llround(w[v] * area_unit);
  const i64 tau = std::llround(area_unit / target);
  auto edge_len = [&](int a, int b) { return std::llround((mesh.V.row(a) - mesh.V.row(b)).norm() * len_unit); };

  std::vector<int> patch, stamp;
  patch.assign(nv, -1);
  stamp.assign(nv, -1);
  std::vector<i64> best(nv, 0);
  std::vector<int> frontier;
  std::size_t frontier_head = 0;
  int scan = 0;
  std::vector<i64> parea;
  using Item = std::pair<i64, int>;  // (distance, vertex): ties popped by smaller vertex id
  std::vector<Item> heap;
  const auto cmp = std::greater<Item>();

  for (;;) {
    int seed = -1;
    while (frontier_head < frontier.size()) {
      const int v = frontier[frontier_head++];
      if (patch[v] < 0 && wq[v] > 0) {
        seed = v;
        break;
      }
    }
    if (seed < 0) {
      while (scan < nv && (patch[scan] >= 0 || wq[scan] <= 0)) ++scan;
      if (scan == nv) break;
      seed = scan;
    }
    const int c = static_cast<int>(parea.size());
    i64 acc = 0;
    heap.clear();
    heap.emplace_back(0, seed);
    stamp[seed] = c;
    best[seed] = 0;
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), cmp);
      const auto [d, v] = heap.back();
      heap.pop_back();
      if (patch[v] >= 0 || d > best[v]) continue;
      patch[v] = c;
      acc += wq[v];
      if (acc >= tau) break;
      for (int e = g.offset[v]; e < g.offset[v + 1]; ++e) {
        const int u = g.target[e];
        if (patch[u] >= 0) continue;
        const i64 nd = d + edge_len(u, v);
        if (stamp[u] != c || nd < best[u]) {
          stamp[u] = c;
          best[u] = nd;
          heap.emplace_back(nd, u);
          std::push_heap(heap.begin(), heap.end(), cmp);
        }
      }
    }
    // Left-over frontier in a canonical order (the heap layout is deterministic too, but sorting
    // makes the order independent of how the heap happened to be arranged).
    std::sort(heap.begin(), heap.end());
    for (const Item& it : heap)
      if (patch[it.second] < 0) frontier.push_back(it.second);
    parea.push_back(acc);
  }

  // Merge under-filled patches. Members are kept as linked lists (head/next) for O(1) splicing.
  const int np = static_cast<int>(parea.size());
  std::vector<int> head(np, -1), tail(np, -1), next(nv, -1), parent(np);
  for (int c = 0; c < np; ++c) parent[c] = c;
  for (int v = 0; v < nv; ++v) {
    const int c = patch[v];
    if (c < 0) continue;
    if (head[c] < 0) head[c] = v;
    else next[tail[c]] = v;
    tail[c] = v;
  }
  auto root = [&](int c) {
    while (parent[c] != c) {
      parent[c] = parent[parent[c]];
      c = parent[c];
    }
    return c;
  };
  for (int c = 0; c < np; ++c) {
    if (parent[c] != c || parea[c] >= tau) continue;
    int bestp = -1;
    for (int v = head[c]; v >= 0; v = next[v])
      for (int e = g.offset[v]; e < g.offset[v + 1]; ++e) {
        const int pu = patch[g.target[e]];
        if (pu < 0) continue;
        const int r = root(pu);
        if (r == c) continue;
        if (bestp < 0 || parea[r] < parea[bestp] || (parea[r] == parea[bestp] && r < bestp)) bestp = r;
      }
    if (bestp < 0) continue;  // isolated small component
    parent[c] = bestp;
    parea[bestp] += parea[c];
    next[tail[bestp]] = head[c];
    tail[bestp] = tail[c];
  }

  rep.clear();
  weight.clear();
  const double d2_unit = std::ldexp(1.0, 40) / (sqrt_area * sqrt_area);
  for (int c = 0; c < np; ++c) {
    if (parent[c] != c) continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    double wsum = 0.0;
    for (int v = head[c]; v >= 0; v = next[v]) {
      centroid += w[v] * mesh.V.row(v).transpose();
      wsum += w[v];
    }
    if (!(wsum > 0.0)) continue;
    centroid /= wsum;
    int bestv = -1;
    i64 bestd = 0;
    for (int v = head[c]; v >= 0; v = next[v]) {
      if (!(w[v] > 0.0)) continue;
      const i64 d = std::llround((mesh.V.row(v).transpose() - centroid).squaredNorm() * d2_unit);
      if (bestv < 0 || d < bestd || (d == bestd && v < bestv)) {
        bestd = d;
        bestv = v;
      }
    }
    rep.push_back(bestv);
    weight.push_back(wsum);
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// IntersectionConfiguration
// ---------------------------------------------------------------------------

IntersectionConfiguration::IntersectionConfiguration(const TriangleMesh& mesh,
                                                     const Eigen::Ref<const Eigen::MatrixXd>& distances,
                                                     const ICOptions& opts)
    : opts_(opts) {
  // --- validation -------------------------------------------------------------
  if (!(std::isfinite(opts.sigma_ratio) && opts.sigma_ratio > 0.0)) fail("sigma_ratio must be finite and > 0");
  if (!(std::isfinite(opts.p) && opts.p >= 1.0)) fail("p must be finite and >= 1");
  if (opts.max_samples < 0) fail("max_samples must be >= 0");
  const int nv = mesh.n_vertices();
  if (mesh.n_faces() == 0) fail("the mesh has no faces");
  if (mesh.F.size() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= nv)) fail("face index out of range");
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (!mesh.V.row(mesh.F(f, k)).allFinite()) fail("non-finite coordinate at a vertex used by a face");
  if (distances.rows() != nv) {
    std::ostringstream os;
    os << "distance matrix has " << distances.rows() << " rows, the mesh has " << nv << " vertices";
    fail(os.str());
  }
  if (distances.cols() < 1) fail("distance matrix has no column (no point)");
  if (distances.cols() > kMaxPoints) {
    std::ostringstream os;
    os << distances.cols() << " points, at most " << kMaxPoints << " are supported (memory grows like m^4)";
    fail(os.str());
  }
  for (Eigen::Index c = 0; c < distances.cols(); ++c)
    for (Eigen::Index r = 0; r < distances.rows(); ++r) {
      const double d = distances(r, c);
      if (!(d >= 0.0)) {  // NaN, negative, -inf
        std::ostringstream os;
        os << "distance (" << r << ", " << c << ") = " << d << " is not >= 0";
        fail(os.str());
      }
    }

  m_ = static_cast<int>(distances.cols());
  const int m = m_;
  const int npairs = m * (m + 1) / 2;

  // --- areas, normalization -----------------------------------------------------
  Eigen::VectorXd w = vertex_areas(mesh);
  area_ = w.sum();
  if (!(std::isfinite(area_) && area_ > 0.0)) fail("total surface area is not positive");
  w /= area_;
  const double sqrt_area = std::sqrt(area_);
  sigma_ = opts.sigma_ratio * sqrt_area;
  const double scale = opts.p / sigma_;  // U = p·d/σ

  std::vector<int> active;
  active.reserve(nv);
  for (int v = 0; v < nv; ++v)
    if (w[v] > 0.0) active.push_back(v);
  const int na = static_cast<int>(active.size());

  // U_ij = min over active vertices of U_i + U_j, U = p·d/σ. When every vertex has positive
  // area (the usual case) the caller's columns are read in place, else compacted first.
  std::vector<double> uij(npairs);
  {
    Eigen::MatrixXd compact;
    if (na < nv) {
      compact.resize(na, m);
      for (int c = 0; c < m; ++c)
        for (int r = 0; r < na; ++r) compact(r, c) = distances(active[r], c);
    }
    const Eigen::Ref<const Eigen::MatrixXd> Dm = na < nv ? Eigen::Ref<const Eigen::MatrixXd>(compact) : distances;
    for (int j = 0; j < m; ++j)
      for (int i = 0; i <= j; ++i) uij[pair_index(i, j)] = (Dm.col(i) + Dm.col(j)).minCoeff() * scale;
  }
  pair_dist_.resize(npairs);
  for (int a = 0; a < npairs; ++a) pair_dist_[a] = uij[a] / opts.p * opts.sigma_ratio;  // d/sqrt(A)

  // --- quadrature samples ---------------------------------------------------------
  std::vector<int> samples;      // vertex ids
  std::vector<double> sweight;   // normalized areas
  if (opts.max_samples == 0 || na <= opts.max_samples) {
    samples = active;
    sweight.resize(na);
    for (int r = 0; r < na; ++r) sweight[r] = w[active[r]];
  } else {
    area_patches(mesh, w, sqrt_area, opts.max_samples, samples, sweight);
  }
  n_samples_ = static_cast<int>(samples.size());

  // --- Gram matrix K = Hᵀ H by sample blocks ------------------------------------------
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(npairs, npairs);
  Eigen::MatrixXd Us, H;
  Eigen::ArrayXd x;
  for (int b0 = 0; b0 < n_samples_; b0 += kSampleBlock) {
    const int bn = std::min(kSampleBlock, n_samples_ - b0);
    Us.resize(bn, m);
    Eigen::ArrayXd sqw(bn);
    for (int s = 0; s < bn; ++s) {
      Us.row(s) = distances.row(samples[b0 + s]) * scale;
      sqw[s] = std::sqrt(sweight[b0 + s]);
    }
    H.resize(bn, npairs);
    for (int j = 0; j < m; ++j)
      for (int i = 0; i <= j; ++i) {
        const int a = pair_index(i, j);
        if (!std::isfinite(uij[a])) {
          H.col(a).setZero();  // s_i and s_j are not connected: no geodesic, G ≡ 0
          continue;
        }
        // Exponent ≤ 0 (uij is the minimum). Eigen's vectorized exp clamps its argument at about
        // −708 (exp(−∞) would come out ~1e-308, not 0), so exponents below kMinExponent, +∞
        // distances included, are flushed to exactly 0 (e^−700 is far below any cut-off anyway).
        x = uij[a] - (Us.col(i) + Us.col(j)).array();
        H.col(a) = ((x < kMinExponent).select(0.0, x.exp()) * sqw).matrix();
      }
    K.selfadjointView<Eigen::Lower>().rankUpdate(H.transpose());
  }

  // --- packed table ------------------------------------------------------------------
  table_.resize(static_cast<std::size_t>(npairs) * (npairs + 1) / 2);
  const double inv_p = 1.0 / opts.p;
  for (int a = 0; a < npairs; ++a)
    for (int b = 0; b <= a; ++b) {
      const double k = std::max(0.0, K(a, b));
      double v;
      if (opts.p == 2.0) v = std::sqrt(k);
      else if (opts.p == 1.0) v = k;
      else v = std::pow(k, inv_p);
      table_[entry_index(a, b)] = v;
    }
}

double IntersectionConfiguration::operator()(int i, int j, int k, int l) const {
  if (i < 0 || j < 0 || k < 0 || l < 0 || i >= m_ || j >= m_ || k >= m_ || l >= m_) {
    std::ostringstream os;
    os << "index (" << i << ", " << j << ", " << k << ", " << l << ") out of range for " << m_ << " points";
    fail(os.str());
  }
  return at_unchecked(i, j, k, l);
}

double IntersectionConfiguration::point_distance(int i, int j) const {
  if (i < 0 || j < 0 || i >= m_ || j >= m_) fail("point index out of range");
  return pair_dist_[pair_index(i, j)];
}

// ---------------------------------------------------------------------------
// ICD
// ---------------------------------------------------------------------------

namespace {

using namespace icd_detail;

// The ICD sum; returns early (a partial sum > raw_bound) once the partial sum exceeds raw_bound.
double icd_sum(const IntersectionConfiguration& source, const IntersectionConfiguration& target,
               const std::vector<std::pair<int, int>>& matches, double raw_bound) {
  check_compatible(source, target);
  for (const auto& mt : matches) check_match(source, target, mt);
  const std::size_t n = matches.size();
  if (n == 0) return 0.0;
  const bool degenerate = source.options().include_degenerate;
  // The sum is over all quadruples of positions, so the positions may be reordered: sorted by
  // source index, and when no source index repeats, the source pair ids of the list increase
  // and the source look-up needs no comparison (entry(ps_u, ps_w) = row(ps_u) + ps_w, w < u).
  std::array<std::pair<int, int>, kMaxStackMatches> sorted_s;
  std::vector<std::pair<int, int>> sorted_h;
  std::pair<int, int>* sorted = sorted_s.data();
  if (n > static_cast<std::size_t>(kMaxStackMatches)) {
    sorted_h = matches;
    sorted = sorted_h.data();
  } else {
    std::copy(matches.begin(), matches.end(), sorted);
  }
  for (std::size_t a = 1; a < n; ++a)  // insertion sort: n is small, no allocation
    for (std::size_t b = a; b > 0 && sorted[b] < sorted[b - 1]; --b) std::swap(sorted[b], sorted[b - 1]);
  bool distinct = true;
  for (std::size_t a = 1; a < n; ++a) distinct = distinct && sorted[a].first != sorted[a - 1].first;
  PairStorage storage;
  PairList L = storage.list(n * (n + 1) / 2);
  build_pairs(sorted, static_cast<int>(n), degenerate, L);
  const double* S = source.table().data();
  const double* T = target.table().data();
  // Σ over unordered classes {u, w} with multiplicity f_u f_w (u ≠ w: ×2).
  double total = 0.0;
  for (int u = 0; u < L.n; ++u) {
    const double row = distinct ? row_sum_sorted(S, T, L, u) : row_sum(S, T, L, u);
    total += L.f[u] * (2.0 * row + L.f[u] * term(S, T, L, u, u));
    if (total > raw_bound) return total;
  }
  return total;
}

double quadruple_count(const IntersectionConfiguration& source, std::size_t size) {
  const double n = static_cast<double>(size);
  const double per_side = source.options().include_degenerate ? n * n : n * (n - 1.0);
  return per_side * per_side;
}

}  // namespace

double intersection_configuration_distance(const IntersectionConfiguration& source,
                                           const IntersectionConfiguration& target,
                                           const std::vector<std::pair<int, int>>& matches) {
  return icd_sum(source, target, matches, std::numeric_limits<double>::infinity());
}

double icd_normalized(const IntersectionConfiguration& source, const IntersectionConfiguration& target,
                      const std::vector<std::pair<int, int>>& matches) {
  const double icd = intersection_configuration_distance(source, target, matches);
  const double terms = quadruple_count(source, matches.size());
  return terms > 0.0 ? icd / terms : 0.0;
}

double icd_normalized_below(const IntersectionConfiguration& source, const IntersectionConfiguration& target,
                            const std::vector<std::pair<int, int>>& matches, double bound) {
  const double terms = quadruple_count(source, matches.size());
  if (!(terms > 0.0)) {
    icd_sum(source, target, matches, 0.0);  // the same input checks
    return 0.0;
  }
  return icd_sum(source, target, matches, bound * terms) / terms;
}

double icd_increment(const IntersectionConfiguration& source, const IntersectionConfiguration& target,
                     const std::vector<std::pair<int, int>>& matches_so_far, std::pair<int, int> new_match) {
  return icd_increment(source, target, matches_so_far.data(), matches_so_far.size(), new_match);
}

double icd_increment(const IntersectionConfiguration& source, const IntersectionConfiguration& target,
                     const std::pair<int, int>* so_far, std::size_t count, std::pair<int, int> new_match) {
  check_compatible(source, target);
  for (std::size_t a = 0; a < count; ++a) check_match(source, target, so_far[a]);
  check_match(source, target, new_match);
  const bool degenerate = source.options().include_degenerate;
  const std::size_t n = count;
  // One list: old pairs first [0, n_old), then the pairs with the new position [n_old, L.n).
  PairStorage storage;
  PairList L = storage.list(n * (n + 1) / 2 + n + 1);
  build_pairs(so_far, static_cast<int>(n), degenerate, L);
  const int n_old = L.n;
  for (std::size_t a = 0; a < n; ++a)
    push_pair(L, new_match.first, so_far[a].first, new_match.second, so_far[a].second, 2.0);
  if (degenerate) push_pair(L, new_match.first, new_match.first, new_match.second, new_match.second, 1.0);
  const double* S = source.table().data();
  const double* T = target.table().data();
  double total = 0.0;
  for (int u = n_old; u < L.n; ++u) {
    const double row = row_sum(S, T, L, u);  // with the old pairs and the earlier new ones
    total += L.f[u] * (2.0 * row + L.f[u] * term(S, T, L, u, u));
  }
  return total;
}

IntersectionConfiguration::Parts IntersectionConfiguration::parts() const {
  Parts p;
  p.options = opts_;
  p.points = m_;
  p.samples = n_samples_;
  p.area = area_;
  p.sigma = sigma_;
  p.pair_distances = pair_dist_;
  p.table = table_;
  return p;
}

IntersectionConfiguration IntersectionConfiguration::restore(Parts p) {
  if (p.points < 0 || p.points > 64) fail("stored table: point count out of range");
  const size_t pairs = static_cast<size_t>(p.points) * (p.points + 1) / 2;
  if (p.pair_distances.size() != pairs) fail("stored table: wrong number of point distances");
  if (p.table.size() != pairs * (pairs + 1) / 2) fail("stored table: wrong number of entries");
  if (!(std::isfinite(p.area) && p.area > 0.0) || !(std::isfinite(p.sigma) && p.sigma > 0.0) || p.samples < 0)
    fail("stored table: bad area, sigma or sample count");
  for (double v : p.table)
    if (!(v >= 0.0)) fail("stored table: an entry is negative or NaN");
  IntersectionConfiguration ic;
  ic.opts_ = p.options;
  ic.m_ = p.points;
  ic.n_samples_ = p.samples;
  ic.area_ = p.area;
  ic.sigma_ = p.sigma;
  ic.pair_dist_ = std::move(p.pair_distances);
  ic.table_ = std::move(p.table);
  return ic;
}

}  // namespace symcorr
