#include "symcorr/dense/surface_map.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/parallel.h"
#include "symcorr/core/topology.h"

namespace symcorr {

std::vector<int> farthest_point_samples(const TriangleMesh& mesh, int count, const std::vector<bool>& allowed) {
  const int nv = mesh.n_vertices();
  if (!allowed.empty() && static_cast<int>(allowed.size()) != nv)
    throw InvalidInputError("farthest point samples: the allowed mask needs one entry per vertex");
  std::vector<char> used(static_cast<size_t>(nv), 0);
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k);
      if (allowed.empty() || allowed[v]) used[static_cast<size_t>(v)] = 1;
    }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int n_used = 0;
  for (int v = 0; v < nv; ++v)
    if (used[v]) {
      centroid += mesh.V.row(v).transpose();
      ++n_used;
    }
  std::vector<int> samples;
  if (n_used == 0 || count <= 0) return samples;
  centroid /= n_used;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(static_cast<size_t>(nv), -inf);
  for (int v = 0; v < nv; ++v)
    if (used[v]) dist[v] = (mesh.V.row(v).transpose() - centroid).squaredNorm();
  // The first sample: farthest from the centroid; then the vertex farthest from all samples.
  int next = static_cast<int>(std::max_element(dist.begin(), dist.end()) - dist.begin());
  for (int v = 0; v < nv; ++v)
    if (used[v]) dist[v] = inf;
  const int want = std::min(count, n_used);
  samples.reserve(static_cast<size_t>(want));
  while (static_cast<int>(samples.size()) < want) {
    samples.push_back(next);
    const Eigen::Vector3d p = mesh.V.row(next).transpose();
    double far = -1.0;
    int arg = -1;
    for (int v = 0; v < nv; ++v) {
      if (!used[v]) continue;
      dist[v] = std::min(dist[v], (mesh.V.row(v).transpose() - p).squaredNorm());
      if (dist[v] > far) {
        far = dist[v];
        arg = v;
      }
    }
    if (arg < 0 || far <= 0.0) break;  // every used vertex coincides with a sample
    next = arg;
  }
  return samples;
}

std::vector<int> nearest_sample(const TriangleMesh& mesh, const std::vector<int>& samples) {
  const int nv = mesh.n_vertices();
  const std::vector<std::vector<int>> adjacency = vertex_adjacency(mesh);
  std::vector<double> dist(static_cast<size_t>(nv), std::numeric_limits<double>::infinity());
  std::vector<int> owner(static_cast<size_t>(nv), -1);
  using Item = std::pair<double, std::pair<int, int>>;  // (distance, (sample index, vertex))
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (size_t s = 0; s < samples.size(); ++s) {
    const int v = samples[s];
    if (v < 0 || v >= nv) throw InvalidInputError("nearest sample: a sample is out of range");
    heap.push({0.0, {static_cast<int>(s), v}});
  }
  while (!heap.empty()) {
    const auto [d, item] = heap.top();
    heap.pop();
    const auto [s, v] = item;
    if (owner[v] >= 0) continue;
    owner[v] = s;
    dist[v] = d;
    for (int w : adjacency[v]) {
      if (owner[w] >= 0) continue;
      const double dw = d + (mesh.V.row(v) - mesh.V.row(w)).norm();
      if (dw < dist[w]) {
        dist[w] = dw;
        heap.push({dw, {s, w}});
      }
    }
  }
  return owner;
}

namespace {

/// The closest point to q of the triangle (a, b, c) of the embedding, from the dot products of
/// the four points only (no temporaries): with e1 = b − a, e2 = c − a, r = q − a, the point
/// a + u e1 + v e2 is at squared distance |r|² − 2u e1·r − 2v e2·r + u²|e1|² + 2uv e1·e2 + v²|e2|².
/// Returns (squared distance, weights of a, b, c).
template <class Row>
std::pair<double, Eigen::Vector3d> triangle_projection(const Row& a, const Row& b, const Row& c, const Eigen::VectorXd& q) {
  const double aa = a.squaredNorm(), bb = b.squaredNorm(), cc = c.squaredNorm(), qq = q.squaredNorm();
  const double ab = a.dot(b), ac = a.dot(c), bc = b.dot(c);
  const double aq = a.dot(q.transpose()), bq = b.dot(q.transpose()), cq = c.dot(q.transpose());
  const double g11 = bb - 2.0 * ab + aa, g12 = bc - ab - ac + aa, g22 = cc - 2.0 * ac + aa;
  const double r1 = bq - ab - aq + aa, r2 = cq - ac - aq + aa, rr = qq - 2.0 * aq + aa;
  auto dist2 = [&](double u, double v) {
    return std::max(0.0, rr - 2.0 * u * r1 - 2.0 * v * r2 + u * u * g11 + 2.0 * u * v * g12 + v * v * g22);
  };
  const double det = g11 * g22 - g12 * g12;
  if (det > 1e-14 * std::max(g11 * g22, 1e-300)) {
    const double u = (g22 * r1 - g12 * r2) / det, v = (g11 * r2 - g12 * r1) / det;
    if (u >= 0.0 && v >= 0.0 && u + v <= 1.0) return {dist2(u, v), Eigen::Vector3d(1.0 - u - v, u, v)};
  }
  // Outside (or degenerate): the nearest point of the three edges, each a clamped 1-D fit.
  auto clamp01 = [](double num, double den) { return den > 0.0 ? std::clamp(num / den, 0.0, 1.0) : 0.0; };
  const double t_ab = clamp01(r1, g11);                       // a + t e1
  const double t_ac = clamp01(r2, g22);                       // a + t e2
  const double g_bc = g11 - 2.0 * g12 + g22;                  // |c − b|²
  const double t_bc = clamp01((r2 - r1) - (g12 - g11), g_bc);  // b + t (c − b) = a + (1 − t) e1 + t e2
  const double d_ab = dist2(t_ab, 0.0), d_ac = dist2(0.0, t_ac), d_bc = dist2(1.0 - t_bc, t_bc);
  if (d_ab <= d_bc && d_ab <= d_ac) return {d_ab, Eigen::Vector3d(1.0 - t_ab, t_ab, 0.0)};
  if (d_bc <= d_ac) return {d_bc, Eigen::Vector3d(0.0, 1.0 - t_bc, t_bc)};
  return {d_ac, Eigen::Vector3d(1.0 - t_ac, 0.0, t_ac)};
}

}  // namespace

SurfaceMap project_to_surface(const TriangleMesh& mesh, const Eigen::Ref<const Eigen::MatrixXd>& embedding, const Eigen::Ref<const Eigen::MatrixXd>& query,
                              const std::vector<int>& start, int threads) {
  const int nv = mesh.n_vertices();
  if (embedding.rows() != nv) throw InvalidInputError("project to surface: the embedding needs one row per vertex");
  if (embedding.cols() != query.cols()) throw InvalidInputError("project to surface: embedding and query columns differ");
  if (static_cast<Eigen::Index>(start.size()) != query.rows())
    throw InvalidInputError("project to surface: one start vertex per query is needed");
  const std::vector<std::vector<int>> adjacency = vertex_adjacency(mesh);
  std::vector<std::vector<int>> faces_of(static_cast<size_t>(nv));
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) faces_of[mesh.F(f, k)].push_back(f);

  SurfaceMap out;
  const Eigen::Index nq = query.rows();
  out.vertex.assign(static_cast<size_t>(nq), -1);
  out.face.assign(static_cast<size_t>(nq), -1);
  out.barycentric = RowMatrixX3d::Zero(nq, 3);
  for (int v : start)
    if (v >= nv) throw InvalidInputError("project to surface: a start vertex is out of range");
  // One query: descend from its start, then project onto the faces around the vertex found.
  auto project = [&](Eigen::Index q) {
    int v = start[static_cast<size_t>(q)];
    if (v < 0) return;
    const Eigen::VectorXd x = query.row(q).transpose();
    double best = (embedding.row(v).transpose() - x).squaredNorm();
    // Steepest descent along the edges; each step strictly lowers the distance, so it ends.
    for (bool moved = true; moved;) {
      moved = false;
      int next = v;
      for (int w : adjacency[v]) {
        const double d = (embedding.row(w).transpose() - x).squaredNorm();
        if (d < best) {
          best = d;
          next = w;
        }
      }
      if (next != v) {
        v = next;
        moved = true;
      }
    }
    out.vertex[static_cast<size_t>(q)] = v;
    double best_face = std::numeric_limits<double>::infinity();
    for (int f : faces_of[v]) {
      const auto [d, w] = triangle_projection(embedding.row(mesh.F(f, 0)), embedding.row(mesh.F(f, 1)),
                                              embedding.row(mesh.F(f, 2)), x);
      if (d < best_face) {
        best_face = d;
        out.face[static_cast<size_t>(q)] = f;
        out.barycentric.row(q) = w.transpose();
      }
    }
  };
  // Queries are independent and each writes only its own rows: split them over threads.
  parallel_ranges(nq, threads, [&](long long first, long long last) {
    for (long long q = first; q < last; ++q) project(static_cast<Eigen::Index>(q));
  });
  return out;
}

}  // namespace symcorr
