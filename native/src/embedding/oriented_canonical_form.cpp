#include "symcorr/embedding/oriented_canonical_form.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "symcorr/core/topology.h"

namespace symcorr {
namespace {

// Signed and absolute volume sums of the faces of the component, embedded with columns
// (0, 1, k) of Y.
void volumes(const TriangleMesh& mesh, const std::vector<bool>& in, const Eigen::MatrixXd& Y, int k, double& signed_v,
             double& abs_v) {
  signed_v = abs_v = 0.0;
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    if (!in[a] || !in[b] || !in[c]) continue;
    const Eigen::Vector3d p(Y(a, 0), Y(a, 1), Y(a, k)), q(Y(b, 0), Y(b, 1), Y(b, k)), r(Y(c, 0), Y(c, 1), Y(c, k));
    const double d = p.dot(q.cross(r)) / 6.0;
    if (!std::isfinite(d)) continue;
    signed_v += d;
    abs_v += std::abs(d);
  }
}

// Areas of the mesh's connected components.
std::vector<double> component_areas(const TriangleMesh& mesh, const FaceComponents& comps, const Eigen::VectorXd& fa) {
  std::vector<double> comp_area(std::max(1, comps.count), 0.0);
  for (int f = 0; f < mesh.n_faces(); ++f)
    if (comps.face_component[f] >= 0 && std::isfinite(fa[f])) comp_area[comps.face_component[f]] += fa[f];
  return comp_area;
}

// Steps 2-5 of the file comment from the first `K` farthest-point samples of `base` (its
// `samples` and `in_component` set; `Dc` their distance columns, at least K of them); `va` the
// vertex areas (weights of the centroid).
OrientedCanonicalForm embed_samples(const TriangleMesh& mesh, const CanonicalFormOptions& o, const Eigen::VectorXd& va,
                                    const OrientedCanonicalForm& base, const Eigen::MatrixXd& Dc, int K) {
  OrientedCanonicalForm out;
  const int n = mesh.n_vertices();
  out.positions = RowMatrixX3d::Zero(n, 3);
  out.in_component = base.in_component;
  out.component = base.component;
  out.samples.assign(base.samples.begin(), base.samples.begin() + K);
  // Classical MDS of the samples.
  Eigen::MatrixXd G2(K, K);
  for (int i = 0; i < K; ++i)
    for (int j = 0; j < K; ++j) {
      const double d = 0.5 * (Dc(out.samples[i], j) + Dc(out.samples[j], i));
      G2(i, j) = d * d;
    }
  if (!G2.allFinite()) return out;
  const Eigen::VectorXd mean = G2.rowwise().mean();
  const Eigen::MatrixXd J = Eigen::MatrixXd::Identity(K, K) - Eigen::MatrixXd::Constant(K, K, 1.0 / K);
  const Eigen::MatrixXd B = -0.5 * J * G2 * J;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(B);
  if (eig.info() != Eigen::Success) return out;
  const int axes = std::min(std::max(3, o.candidate_axes), K);
  // Eigenvalues ascending: take the largest `axes` positive ones; fix each vector's sign so that
  // its largest-magnitude entry is positive (deterministic).
  Eigen::MatrixXd Lsharp(K, axes);
  int used = 0;
  for (int c = K - 1; c >= 0 && used < axes; --c) {
    const double lambda = eig.eigenvalues()[c];
    if (!(lambda > 1e-12 * std::max(1.0, eig.eigenvalues()[K - 1]))) break;
    Eigen::VectorXd u = eig.eigenvectors().col(c);
    Eigen::Index imax = 0;
    u.cwiseAbs().maxCoeff(&imax);
    if (u[imax] < 0) u = -u;
    Lsharp.col(used++) = u / std::sqrt(lambda);
  }
  if (used < 3) return out;
  // Landmark MDS of every vertex of the component.
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n, used);
  for (int v = 0; v < n; ++v) {
    if (!out.in_component[v]) continue;
    Eigen::RowVectorXd delta = Dc.row(v).head(K).array().square();
    if (!delta.allFinite()) continue;
    Y.row(v) = -0.5 * (delta - mean.transpose()) * Lsharp.leftCols(used);
  }
  // The third axis: the candidate with the most orientation-consistent embedding.
  double best_ratio = 0.0, best_signed = 0.0;
  int best_k = 2;
  for (int k = 2; k < used; ++k) {
    double sv = 0, av = 0;
    volumes(mesh, out.in_component, Y, k, sv, av);
    const double ratio = av > 0 ? sv / av : 0.0;
    if (std::abs(ratio) > std::abs(best_ratio) + 1e-12) {
      best_ratio = ratio;
      best_signed = sv;
      best_k = k;
    }
  }
  out.third_axis = best_k;
  const double flip = best_signed < 0 ? -1.0 : 1.0;
  out.volume_ratio = std::abs(best_ratio);
  out.decided = out.volume_ratio >= o.min_volume_ratio;
  // Positions and the area-weighted centroid.
  double wsum = 0.0;
  Eigen::RowVector3d acc = Eigen::RowVector3d::Zero();
  for (int v = 0; v < n; ++v) {
    if (!out.in_component[v]) continue;
    out.positions.row(v) << Y(v, 0), Y(v, 1), flip * Y(v, best_k);
    acc += va[v] * out.positions.row(v);
    wsum += va[v];
  }
  out.centroid = wsum > 0 ? Eigen::RowVector3d(acc / wsum) : Eigen::RowVector3d::Zero();
  for (int v = 0; v < n; ++v)
    if (!out.in_component[v]) out.positions.row(v) = out.centroid;
  return out;
}

// The oriented canonical form of component `comp` (steps 1-5 of the file comment), with its
// check forms (`CanonicalFormOptions::check_samples`) from the first samples of the same sequence.
OrientedCanonicalForm form_of_component(const TriangleMesh& mesh, const HeatMethodSolver& heat,
                                        const CanonicalFormOptions& o, const FaceComponents& comps,
                                        const Eigen::VectorXd& va, int comp) {
  OrientedCanonicalForm out;
  const int n = mesh.n_vertices();
  out.positions = RowMatrixX3d::Zero(n, 3);
  out.in_component.assign(n, false);
  out.component = comp;
  if (n < 4 || mesh.n_faces() < 4) return out;
  int first = -1;
  for (int v = 0; v < n && first < 0; ++v)
    if (comps.vertex_component[v] == comp) first = v;
  if (first < 0) return out;
  for (int v = 0; v < n; ++v) out.in_component[v] = comps.vertex_component[v] == comp;

  // Farthest-point samples; the first is the vertex farthest from `first`. Farthest-point
  // sampling is greedy, so the first K samples of a longer sequence are the K-sample sequence.
  const int K = std::max(4, o.samples);
  int K_all = K;
  for (int k : o.check_samples) K_all = std::max(K_all, k);
  Eigen::MatrixXd Dc(n, K_all);  // distance columns of the samples
  Eigen::VectorXd mind = heat.distance(first);
  auto farthest = [&](const Eigen::VectorXd& d) {
    int best = -1;
    for (int v = 0; v < n; ++v)
      if (out.in_component[v] && std::isfinite(d[v]) && (best < 0 || d[v] > d[best])) best = v;
    return best;
  };
  for (int k = 0; k < K_all; ++k) {
    const int s = farthest(mind);
    if (s < 0) break;
    out.samples.push_back(s);
    Dc.col(k) = heat.distance(s);
    mind = k == 0 ? Eigen::VectorXd(Dc.col(0)) : Eigen::VectorXd(mind.cwiseMin(Dc.col(k)));
  }
  if (static_cast<int>(out.samples.size()) < K) {
    out.samples.clear();
    return out;
  }
  OrientedCanonicalForm form = embed_samples(mesh, o, va, out, Dc, K);
  for (int k : o.check_samples)
    if (k >= 4 && k != K && k <= static_cast<int>(out.samples.size()))
      form.checks.push_back(embed_samples(mesh, o, va, out, Dc, k));
  return form;
}

}  // namespace

std::vector<OrientedCanonicalForm> oriented_canonical_forms(const TriangleMesh& mesh, const HeatMethodSolver& heat,
                                                            const CanonicalFormOptions& o, double min_area_share,
                                                            const std::vector<int>& points) {
  const FaceComponents comps = face_components(mesh);
  const Eigen::VectorXd fa = face_areas(mesh);
  const std::vector<double> area = component_areas(mesh, comps, fa);
  const Eigen::VectorXd va = vertex_areas(mesh);  // once for the forms and their check forms
  std::vector<int> held(area.size(), 0);
  for (int v : points)
    if (v >= 0 && v < mesh.n_vertices() && comps.vertex_component[v] >= 0) ++held[comps.vertex_component[v]];
  std::vector<int> order(area.size());
  for (size_t c = 0; c < order.size(); ++c) order[c] = static_cast<int>(c);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return area[a] > area[b]; });
  std::vector<OrientedCanonicalForm> forms;
  for (int c : order) {
    if (!(area[c] >= min_area_share * area[order[0]]) && c != order[0]) break;
    if (!points.empty() && held[c] < 3) continue;
    forms.push_back(form_of_component(mesh, heat, o, comps, va, c));
  }
  return forms;
}

OrientedCanonicalForm oriented_canonical_form(const TriangleMesh& mesh, const HeatMethodSolver& heat,
                                              const CanonicalFormOptions& o) {
  return oriented_canonical_forms(mesh, heat, o, 2.0).front();  // a share above 1: the largest only
}

double stable_canonical_chirality(const OrientedCanonicalForm& form, int a, int b, int c) {
  const double h = canonical_chirality(form, a, b, c);
  for (const OrientedCanonicalForm& check : form.checks) {
    if (!check.decided) continue;
    const double x = canonical_chirality(check, a, b, c);
    if (x == 0.0 || (x > 0) != (h > 0)) return 0.0;
  }
  return h;
}

double canonical_chirality(const OrientedCanonicalForm& form, int a, int b, int c) {
  const int n = static_cast<int>(form.positions.rows());
  if (a < 0 || b < 0 || c < 0 || a >= n || b >= n || c >= n) return 0.0;
  const Eigen::Vector3d pa = (form.positions.row(a) - form.centroid).transpose(),
                        pb = (form.positions.row(b) - form.centroid).transpose(),
                        pc = (form.positions.row(c) - form.centroid).transpose();
  const double scale = pa.norm() * pb.norm() * pc.norm();
  if (!(scale > 0)) return 0.0;
  const double d = pa.dot(pb.cross(pc)) / scale;
  return std::isfinite(d) ? d : 0.0;
}

}  // namespace symcorr
