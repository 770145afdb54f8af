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

/// Closest point to q of the segment a + t (b − a), t ∈ [0, 1]: (squared distance, t).
std::pair<double, double> segment_projection(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& q) {
  const Eigen::VectorXd d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp(d.dot(q - a) / len2, 0.0, 1.0) : 0.0;
  return {(a + t * d - q).squaredNorm(), t};
}

/// Closest point to q of the triangle (a, b, c) in the embedding: (squared distance, weights).
std::pair<double, Eigen::Vector3d> triangle_projection(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                                       const Eigen::VectorXd& c, const Eigen::VectorXd& q) {
  const Eigen::VectorXd e1 = b - a, e2 = c - a, r = q - a;
  const double g11 = e1.dot(e1), g12 = e1.dot(e2), g22 = e2.dot(e2);
  const double det = g11 * g22 - g12 * g12;
  if (det > 1e-14 * std::max(g11 * g22, 1e-300)) {
    const double r1 = e1.dot(r), r2 = e2.dot(r);
    const double u = (g22 * r1 - g12 * r2) / det, v = (g11 * r2 - g12 * r1) / det;
    if (u >= 0.0 && v >= 0.0 && u + v <= 1.0)
      return {(a + u * e1 + v * e2 - q).squaredNorm(), Eigen::Vector3d(1.0 - u - v, u, v)};
  }
  // Outside (or degenerate): the nearest of the three edges.
  const auto ab = segment_projection(a, b, q), bc = segment_projection(b, c, q), ca = segment_projection(c, a, q);
  if (ab.first <= bc.first && ab.first <= ca.first) return {ab.first, Eigen::Vector3d(1.0 - ab.second, ab.second, 0.0)};
  if (bc.first <= ca.first) return {bc.first, Eigen::Vector3d(0.0, 1.0 - bc.second, bc.second)};
  return {ca.first, Eigen::Vector3d(ca.second, 0.0, 1.0 - ca.second)};
}

}  // namespace

SurfaceMap project_to_surface(const TriangleMesh& mesh, const Eigen::MatrixXd& embedding, const Eigen::MatrixXd& query,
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
      const auto [d, w] = triangle_projection(embedding.row(mesh.F(f, 0)).transpose(), embedding.row(mesh.F(f, 1)).transpose(),
                                              embedding.row(mesh.F(f, 2)).transpose(), x);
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
