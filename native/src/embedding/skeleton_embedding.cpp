#include "symcorr/embedding/skeleton_embedding.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <queue>
#include <sstream>
#include <utility>
#include <vector>

#include "symcorr/core/assert.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/geodesics/skeleton_geodesics.h"

namespace symcorr {
namespace {

[[noreturn]] void fail(const std::string& msg) { throw InvalidInputError("embed_skeleton: " + msg); }

/// A maximal path of regular nodes between two anchors (non-regular nodes).
struct Chain {
  std::vector<int> nodes;   ///< anchor, interior..., anchor (the two anchors may be the same node)
  std::vector<double> arc;  ///< cumulative arc length at each entry of `nodes`
  int quota = 0;            ///< interior nodes chosen as landmarks
  int interior() const { return static_cast<int>(nodes.size()) - 2; }
  double length() const { return arc.back(); }
};

/// Unique-neighbour adjacency of the unbroken edges (self loops dropped), sorted.
std::vector<std::vector<int>> unbroken_adjacency(const Skeleton& skel, const std::vector<bool>& broken) {
  std::vector<std::vector<int>> adj(skel.n_nodes());
  for (int e = 0; e < skel.n_edges(); ++e) {
    if (!broken.empty() && broken[e]) continue;
    const int a = skel.edges[e][0], b = skel.edges[e][1];
    if (a == b) continue;
    adj[a].push_back(b);
    adj[b].push_back(a);
  }
  for (auto& l : adj) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
  }
  return adj;
}

/// Chains of one part. `anchor` is read and, for a pure cycle, updated.
std::vector<Chain> part_chains(const Skeleton& skel, const std::vector<std::vector<int>>& adj,
                               const std::vector<int>& nodes, std::vector<char>& anchor) {
  bool any = false;
  for (int v : nodes) any = any || anchor[v];
  if (!any) anchor[nodes.front()] = 1;  // pure cycle: its smallest node closes the chain
  std::vector<char> visited(skel.n_nodes(), 0);
  std::vector<Chain> chains;
  for (int a : nodes) {
    if (!anchor[a]) continue;
    for (int b : adj[a]) {
      if (anchor[b] || visited[b]) continue;
      Chain c;
      c.nodes.push_back(a);
      int prev = a, cur = b;
      while (!anchor[cur]) {
        visited[cur] = 1;
        c.nodes.push_back(cur);
        SYMCORR_ASSERT(adj[cur].size() == 2, "a regular node must have two neighbours");
        const int next = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
        prev = cur;
        cur = next;
      }
      c.nodes.push_back(cur);
      c.arc.assign(c.nodes.size(), 0.0);
      for (size_t i = 1; i < c.nodes.size(); ++i)
        c.arc[i] = c.arc[i - 1] + (skel.positions.row(c.nodes[i]) - skel.positions.row(c.nodes[i - 1])).norm();
      chains.push_back(std::move(c));
    }
  }
  return chains;
}

/// Choose `c.quota` interior entries (1-based positions in `c.nodes`) evenly spaced by arc length.
std::vector<int> chain_picks(const Chain& c) {
  const int k = c.interior(), q = c.quota;
  std::vector<int> picks;
  picks.reserve(q);
  int last = 0;
  for (int t = 1; t <= q; ++t) {
    const double target = c.length() * t / (q + 1);
    // nearest interior entry by arc length
    const auto it = std::lower_bound(c.arc.begin() + 1, c.arc.begin() + 1 + k, target);
    int idx = static_cast<int>(it - c.arc.begin());
    if (idx > k) idx = k;
    if (idx > 1 && std::abs(c.arc[idx - 1] - target) <= std::abs(c.arc[idx] - target)) --idx;
    idx = std::max(idx, last + 1);      // strictly increasing
    idx = std::min(idx, k - (q - t));   // leave room for the remaining picks
    picks.push_back(idx);
    last = idx;
  }
  return picks;
}

/// Landmark selection of a large part (see the header). Returns a landmark flag per node id.
void select_landmarks(std::vector<Chain>& chains, const std::vector<int>& nodes, const std::vector<char>& anchor,
                      int budget, std::vector<char>& is_landmark) {
  int used = 0;
  for (int v : nodes)
    if (anchor[v]) {
      is_landmark[v] = 1;
      ++used;
    }
  // Minimum quotas so that loops keep their shape.
  std::map<std::pair<int, int>, int> multiplicity;
  for (const Chain& c : chains)
    ++multiplicity[{std::min(c.nodes.front(), c.nodes.back()), std::max(c.nodes.front(), c.nodes.back())}];
  for (Chain& c : chains) {
    const bool closed = c.nodes.front() == c.nodes.back();
    const bool parallel =
        multiplicity[{std::min(c.nodes.front(), c.nodes.back()), std::max(c.nodes.front(), c.nodes.back())}] > 1;
    c.quota = std::min(c.interior(), closed ? 2 : (parallel ? 1 : 0));
    used += c.quota;
  }
  // Remaining budget: always to the chain with the widest spacing length / (quota + 1).
  using Item = std::pair<double, int>;  // (spacing, -chain index): larger spacing, then smaller index first
  std::priority_queue<Item> pq;
  for (int i = 0; i < static_cast<int>(chains.size()); ++i)
    if (chains[i].quota < chains[i].interior()) pq.push({chains[i].length() / (chains[i].quota + 1), -i});
  while (used < budget && !pq.empty()) {
    const int i = -pq.top().second;
    pq.pop();
    Chain& c = chains[i];
    ++c.quota;
    ++used;
    if (c.quota < c.interior()) pq.push({c.length() / (c.quota + 1), -i});
  }
  for (const Chain& c : chains)
    for (int idx : chain_picks(c)) is_landmark[c.nodes[idx]] = 1;
}

/// Centre the part's rows and rotate them to principal axes (optional).
void normalize_pose(RowMatrixX3d& pos, const std::vector<int>& nodes, bool align) {
  Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
  for (int v : nodes) mean += pos.row(v);
  mean /= static_cast<double>(nodes.size());
  for (int v : nodes) pos.row(v) -= mean;
  if (!align || nodes.size() < 2) return;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int v : nodes) cov += pos.row(v).transpose() * pos.row(v);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Eigen::Matrix3d u;
  for (int c = 0; c < 3; ++c) u.col(c) = es.eigenvectors().col(2 - c);  // descending variance
  for (int c = 0; c < 3; ++c) {
    double m3 = 0.0, a3 = 0.0, big = 0.0, big_val = 0.0;
    for (int v : nodes) {
      const double y = pos.row(v).dot(u.col(c).transpose());
      m3 += y * y * y;
      a3 += std::abs(y * y * y);
      if (std::abs(y) > big) {
        big = std::abs(y);
        big_val = y;
      }
    }
    const bool flip = std::abs(m3) > 1e-9 * a3 ? m3 < 0 : big_val < 0;
    if (flip) u.col(c) = -u.col(c);
  }
  for (int v : nodes) pos.row(v) = (pos.row(v) * u).eval();
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

SkeletonEmbedding embed_skeleton(const Skeleton& skel, const std::vector<bool>& edge_broken,
                                 const SkeletonEmbeddingOptions& opts) {
  const auto t_start = std::chrono::steady_clock::now();
  if (opts.smacof.dimensions < 1 || opts.smacof.dimensions > 3)
    fail("smacof.dimensions must be 1, 2 or 3, got " + std::to_string(opts.smacof.dimensions));
  if (opts.smacof.init != SmacofInit::Classical)
    fail("smacof.init must be Classical (a given start cannot be shared by several parts)");
  if (opts.max_nodes_per_part < 2) fail("max_nodes_per_part must be >= 2, got " + std::to_string(opts.max_nodes_per_part));
  const int n = skel.n_nodes();
  if (!edge_broken.empty() && static_cast<int>(edge_broken.size()) != skel.n_edges()) {
    std::ostringstream os;
    os << "edge_broken has " << edge_broken.size() << " entries, the skeleton has " << skel.n_edges() << " edges";
    fail(os.str());
  }
  SkeletonEmbedding out;
  out.positions = RowMatrixX3d::Zero(n, 3);
  out.part.assign(n, -1);
  if (n == 0) {
    out.total_ms = ms_since(t_start);
    return out;
  }

  Eigen::MatrixXd dist;
  {
    ScopedStageTimer t(out.timings, "geodesics");
    dist = skeleton_all_pairs_distances(skel, edge_broken);  // validates edges and positions
  }
  const std::vector<std::vector<int>> adj = unbroken_adjacency(skel, edge_broken);

  // Parts, numbered by smallest node id.
  std::vector<std::vector<int>> parts;
  for (int s = 0; s < n; ++s) {
    if (out.part[s] >= 0) continue;
    const int id = static_cast<int>(parts.size());
    std::vector<int> members{s};
    out.part[s] = id;
    for (size_t h = 0; h < members.size(); ++h)
      for (int b : adj[members[h]])
        if (out.part[b] < 0) {
          out.part[b] = id;
          members.push_back(b);
        }
    std::sort(members.begin(), members.end());
    parts.push_back(std::move(members));
  }
  out.n_parts = static_cast<int>(parts.size());

  std::vector<char> anchor(n, 0);
  for (int v = 0; v < n; ++v) anchor[v] = adj[v].size() != 2;
  std::vector<char> is_landmark(n, 0);
  const int dims = opts.smacof.dimensions;

  for (const std::vector<int>& nodes : parts) {
    const int m = static_cast<int>(nodes.size());
    std::vector<Chain> chains;
    std::vector<int> landmarks;
    {
      ScopedStageTimer t(out.timings, "interpolation");
      if (m > opts.max_nodes_per_part) {
        chains = part_chains(skel, adj, nodes, anchor);
        select_landmarks(chains, nodes, anchor, opts.max_nodes_per_part, is_landmark);
        for (int v : nodes)
          if (is_landmark[v]) landmarks.push_back(v);
      } else {
        landmarks = nodes;
      }
    }
    const int l = static_cast<int>(landmarks.size());
    SmacofResult r;
    {
      ScopedStageTimer t(out.timings, "smacof");
      Eigen::MatrixXd d(l, l);
      for (int j = 0; j < l; ++j)
        for (int i = 0; i < l; ++i) d(i, j) = dist(landmarks[i], landmarks[j]);
      r = smacof(d, opts.smacof);
    }
    ScopedStageTimer t(out.timings, "interpolation");
    for (int i = 0; i < l; ++i)
      for (int c = 0; c < dims; ++c) out.positions(landmarks[i], c) = r.points(i, c);
    for (const Chain& c : chains) {
      int prev = 0;  // entry index of the last landmark met along the chain
      const int last = static_cast<int>(c.nodes.size()) - 1;
      for (int i = 1; i < last; ++i) {
        if (is_landmark[c.nodes[i]]) {
          prev = i;
          continue;
        }
        int next = i + 1;
        while (next < last && !is_landmark[c.nodes[next]]) ++next;
        const double span = c.arc[next] - c.arc[prev];
        const double f = span > 0 ? (c.arc[i] - c.arc[prev]) / span : 0.0;
        out.positions.row(c.nodes[i]) =
            (1.0 - f) * out.positions.row(c.nodes[prev]) + f * out.positions.row(c.nodes[next]);
      }
    }
    normalize_pose(out.positions, nodes, opts.align_principal_axes);
    out.part_size.push_back(m);
    out.part_landmarks.push_back(l);
    out.part_stress.push_back(r.stress);
    out.part_normalized_stress.push_back(r.normalized_stress);
    out.part_iterations.push_back(r.iterations);
    out.part_converged.push_back(r.converged);
  }
  out.total_ms = ms_since(t_start);
  return out;
}

}  // namespace symcorr
