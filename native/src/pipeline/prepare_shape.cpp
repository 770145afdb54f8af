#include "symcorr/pipeline/prepare_shape.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/option_checks.h"
#include "symcorr/embedding/oriented_canonical_form.h"
#include "symcorr/features/side_relation.h"
#include "symcorr/features/limb_bend.h"
#include "symcorr/geodesics/heat_method.h"
#include "symcorr/geodesics/skeleton_geodesics.h"
#include "symcorr/skeleton/decimate_tracked.h"

namespace symcorr {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Orientation check: fraction of manifold edges whose two faces traverse them the same way,
// and the signed volume about the centroid.
void check_orientation(const TriangleMesh& m, double& inconsistent_fraction, double& signed_volume) {
  std::map<std::pair<int, int>, int> dir;  // (min,max) -> +1 per a<b traversal, -1 per b<a... counted
  std::map<std::pair<int, int>, int> uses;
  for (int f = 0; f < m.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
      if (a == b) continue;
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      dir[key] += a < b ? 1 : -1;
      ++uses[key];
    }
  int manifold = 0, bad = 0;
  for (const auto& [key, u] : uses) {
    if (u != 2) continue;
    ++manifold;
    if (dir[key] != 0) ++bad;
  }
  inconsistent_fraction = manifold ? double(bad) / manifold : 0.0;
  Eigen::RowVector3d c = m.V.colwise().mean();
  signed_volume = 0.0;
  for (int f = 0; f < m.n_faces(); ++f) {
    const Eigen::Vector3d a = (m.V.row(m.F(f, 0)) - c).transpose(), b = (m.V.row(m.F(f, 1)) - c).transpose(),
                          d = (m.V.row(m.F(f, 2)) - c).transpose();
    signed_volume += a.dot(b.cross(d)) / 6.0;
  }
}

// The partners of the pairs found from the shape's main symmetry axis (the one most pairs were
// found from), -1 elsewhere: the body's left-right direction is that axis's
// (features/side_relation.h); pairs of other axes (the fingers of one hand) are local symmetries
// and count as unpaired features there.
std::vector<int> main_axis_partners(const PreparedShape& S) {
  const int N = S.skeleton.n_nodes();
  std::vector<int> axis_of_node(N, -1);
  for (size_t a = 0; a < S.symmetry.axes.size(); ++a)
    for (int n : S.symmetry.axes[a])
      if (n >= 0 && n < N && axis_of_node[n] < 0) axis_of_node[n] = static_cast<int>(a);
  std::vector<int> pair_axis(S.features.size(), -1), pairs_on_axis(S.symmetry.axes.size(), 0);
  for (size_t f = 0; f < S.features.size(); ++f) {
    const int node = S.features[f].node;
    const int core = node < static_cast<int>(S.symmetry.symmetry_core.size()) ? S.symmetry.symmetry_core[node] : -1;
    if (S.partner[f] >= 0 && core >= 0 && core < N) pair_axis[f] = axis_of_node[core];
    if (pair_axis[f] >= 0) ++pairs_on_axis[pair_axis[f]];
  }
  std::vector<int> partner(S.features.size(), -1);
  if (pairs_on_axis.empty()) return partner;
  const int main_axis =
      static_cast<int>(std::max_element(pairs_on_axis.begin(), pairs_on_axis.end()) - pairs_on_axis.begin());
  for (size_t f = 0; f < S.features.size(); ++f)
    if (pair_axis[f] == main_axis && pair_axis[S.partner[f]] == main_axis) partner[f] = S.partner[f];
  return partner;
}

}  // namespace

void validate_options(const PrepareOptions& o) {
  validate_options(o.skeleton);
  check_option("trunk_min_pairs", o.trunk_min_pairs, 0, 1000);
  check_option("canonical_samples", o.canonical_form.samples, 4, 10000);
  check_option("canonical_candidate_axes", o.canonical_form.candidate_axes, 3, 100);
  check_option("canonical_min_volume_ratio", o.canonical_form.min_volume_ratio, 0, 1);
  for (int k : o.canonical_form.check_samples) check_option("canonical check_samples", k, 4, 10000);
  check_option("orientation_min_chirality", o.orientation_min_chirality, 0, 1);
  check_option("orientation_component_share", o.orientation_component_share, 0, 1e6);
  check_option_above("ic_sigma_ratio", o.ic.sigma_ratio, 0, 100);
  check_option("profile_bins", o.profile.bins, 2, 100000);
  check_option_above("profile_range", o.profile.range, 0, 1e6);
}

PreparedShape prepare_shape(const TriangleMesh& mesh, const PrepareOptions& opt, const Skeleton* given,
                            const std::string& name) {
  validate_options(opt);
  PreparedShape S;
  S.name = name;
  S.mesh = mesh;
  // A mesh larger than `SkeletonOptions::max_input_vertices` is decimated once
  // (`decimate_tracked_frame_free`), and the skeleton (when extracted: the same one
  // `extract_skeleton` gives) and every surface stage run on that copy. They measure smooth,
  // area-normalized quantities; a scan's millions of vertices only cost time and memory there.
  // Results refer to the input's vertices through the decimation's vertex map.
  DecimatedMesh proxy;
  const TriangleMesh* surface = &mesh;
  std::vector<int> on_surface;  // #V input vertex -> vertex of `surface` (empty: the same)
  const int max_vertices = opt.skeleton.max_input_vertices;
  if (max_vertices > 0 && mesh.n_vertices() > max_vertices) {
    ScopedStageTimer t(S.timings, "surface_proxy");
    validate_mesh(mesh);
    try {
      proxy = decimate_tracked_frame_free(mesh, max_vertices / 2, opt.skeleton.decimation_max_aspect);
      surface = &proxy.mesh;
      on_surface = proxy.vertex_map;
      S.messages.push_back("skeleton and surface stages on a decimated copy (" + std::to_string(proxy.mesh.n_vertices()) +
                           " of " + std::to_string(mesh.n_vertices()) + " vertices)");
    } catch (const TopologyError&) {  // not manifold: the whole mesh, only slower
      S.messages.push_back("surface stages on all " + std::to_string(mesh.n_vertices()) +
                           " vertices (the mesh is not manifold, so it could not be decimated)");
    }
  }
  {
    ScopedStageTimer t(S.timings, "skeleton");
    if (given) {
      validate_mesh(mesh);
      S.skeleton = *given;
      normalize_skeleton(S.skeleton);
      if (static_cast<int>(S.skeleton.vertex_node.size()) != mesh.n_vertices()) {
        remap_skeleton_to_mesh(S.skeleton, mesh);
        S.messages.push_back("given skeleton re-mapped to the mesh vertices");
      } else if (S.skeleton.radius.size() != S.skeleton.n_nodes() || S.skeleton.radius.isZero()) {
        update_node_radii(S.skeleton, mesh);
      }
      validate_skeleton(S.skeleton, mesh.n_vertices());
    } else {
      SkeletonOptions so = opt.skeleton;
      if (!so.progress) so.progress = opt.progress;
      if (!on_surface.empty()) so.max_input_vertices = 0;  // already decimated
      SkeletonResult r = extract_skeleton(*surface, so);
      S.skeleton = std::move(r.skeleton);
      if (!on_surface.empty()) {  // node of each input vertex: that of the copy's vertex it went to
        std::vector<int> node(mesh.n_vertices());
        for (int v = 0; v < mesh.n_vertices(); ++v) node[v] = S.skeleton.vertex_node[on_surface[v]];
        S.skeleton.vertex_node = std::move(node);
      }
      S.messages.insert(S.messages.end(), r.messages.begin(), r.messages.end());
      S.timings.merge(r.timings, "skeleton.");
    }
  }
  const Skeleton& sk = S.skeleton;
  const int N = sk.n_nodes();
  report_progress(opt.progress, "prepare", 0.3);

  // Feature nodes, symmetry, structure.
  ScopedStageTimer t_sym(S.timings, "symmetry");
  std::vector<bool> is_feature(N, false);
  for (int i = 0; i < N; ++i) is_feature[i] = sk.kind[i] != NodeKind::Regular;
  if (opt.use_symmetry) {
    S.symmetry = detect_symmetry(sk, is_feature, opt.symmetry);
  } else {
    S.symmetry.links = skeleton_links(sk, is_feature);
    S.symmetry.node_score = Eigen::VectorXd::Zero(N);
    S.symmetry.partner.assign(N, -1);
    S.symmetry.symmetry_core.assign(N, -1);
    S.symmetry.group_of.assign(N, -1);
  }
  t_sym.stop();
  ScopedStageTimer t_diag(S.timings, "diagnosis");
  if (opt.use_diagnosis) {
    S.structure = diagnose_structure(sk, S.symmetry, is_feature, opt.diagnosis);
  } else {
    SymmetryInfo none;
    none.partner.assign(N, -1);
    none.symmetry_core.assign(N, -1);
    none.group_of.assign(N, -1);
    DiagnosisOptions off;
    off.components_scoping = off.unity_adjusting = off.genus_reduction = false;
    S.structure = diagnose_structure(sk, none, is_feature, off);
  }
  if (std::none_of(is_feature.begin(), is_feature.end(), [](bool b) { return b; })) {
    // A skeleton made of cycles only (a torus): promote its broadest node.
    int broadest = 0;
    for (int i = 1; i < N; ++i)
      if (sk.radius[i] > sk.radius[broadest]) broadest = i;
    is_feature[broadest] = true;
    S.messages.push_back("the skeleton has no junction and no end: its broadest node is used as feature node");
  }
  // Kinds of the sub-skeletons: degrees without the weak connecters, so that a prop
  // joined to a hand tip leaves the hand an end (and the prop's tip too).
  std::vector<int> part_degree(N, 0);
  for (int e = 0; e < sk.n_edges(); ++e)
    if (!S.structure.weak_edge[e]) {
      ++part_degree[sk.edges[e][0]];
      ++part_degree[sk.edges[e][1]];
    }
  for (int i = 0; i < N; ++i)
    if (part_degree[i] != 2) is_feature[i] = true;
  // The IC table grows like m^4: keep at most kMaxFeatures feature nodes, dropping
  // the ends with the shortest terminal links first (noise spurs of a detailed skeleton).
  constexpr int kMaxFeatures = 60;
  {
    int count = static_cast<int>(std::count(is_feature.begin(), is_feature.end(), true));
    if (count > kMaxFeatures) {
      std::vector<std::pair<double, int>> ends;
      for (const auto& L : S.symmetry.links)
        for (int v : {L.from, L.to})
          if (sk.kind[v] == NodeKind::End && is_feature[v]) ends.push_back({L.length, v});
      std::sort(ends.begin(), ends.end());
      for (const auto& [len, v] : ends) {
        if (count <= kMaxFeatures) break;
        if (!is_feature[v]) continue;
        is_feature[v] = false;
        --count;
      }
      std::vector<std::pair<double, int>> rest;
      for (int i = 0; i < N; ++i)
        if (is_feature[i]) rest.push_back({sk.radius[i], i});
      std::sort(rest.begin(), rest.end());
      for (size_t k = 0; count > kMaxFeatures && k < rest.size(); ++k, --count) is_feature[rest[k].second] = false;
      S.messages.push_back("skeleton has too many feature nodes: kept the " + std::to_string(kMaxFeatures) +
                           " most significant");
    }
  }
  auto part_kind = [&](int i) {
    return part_degree[i] <= 1 ? NodeKind::End : (part_degree[i] == 2 ? NodeKind::Regular : NodeKind::Junction);
  };
  S.feature_of_node.assign(N, -1);
  for (int i = 0; i < N; ++i)
    if (is_feature[i]) {
      S.feature_of_node[i] = static_cast<int>(S.features.size());
      S.features.push_back({i, part_kind(i), feature_surface_vertex(sk, mesh, i)});
    }
  t_diag.stop();
  const int F = S.n_features();
  if (F == 0) throw InvalidInputError("the skeleton has no feature node (no junction and no end)");

  // Per-feature measures.
  ScopedStageTimer t_meas(S.timings, "measures");
  const std::vector<bool>& weak = S.structure.weak_edge;
  const Eigen::MatrixXd G = skeleton_all_pairs_distances(sk, weak);
  std::vector<double> part_len(S.structure.n_parts, 0.0), part_rad(S.structure.n_parts, 0.0);
  std::vector<int> part_cnt(S.structure.n_parts, 0);
  for (int e = 0; e < sk.n_edges(); ++e)
    if (!weak[e]) part_len[S.structure.part[sk.edges[e][0]]] += skeleton_edge_length(sk, e);
  for (int i = 0; i < N; ++i) {
    part_rad[S.structure.part[i]] += sk.radius[i];
    ++part_cnt[S.structure.part[i]];
  }
  for (int p = 0; p < S.structure.n_parts; ++p) {
    part_rad[p] = part_cnt[p] ? part_rad[p] / part_cnt[p] : 1.0;
    if (part_len[p] <= 0) part_len[p] = 1.0;
    if (part_rad[p] <= 0) part_rad[p] = 1.0;
  }
  // Centricity: mean distance to the nodes of the same part, normalized by the part's maximum.
  std::vector<double> cent(N, 0.0), part_max(S.structure.n_parts, 0.0);
  for (int i = 0; i < N; ++i) {
    double s = 0;
    int c = 0;
    for (int j = 0; j < N; ++j)
      if (std::isfinite(G(i, j))) {
        s += G(i, j);
        ++c;
      }
    cent[i] = c ? s / c : 0.0;
    part_max[S.structure.part[i]] = std::max(part_max[S.structure.part[i]], cent[i]);
  }
  // Trunk distance normalized by the maximum within the same dominating core path; with
  // `trunk_by_paired` the maximum over the features that have a symmetric partner (the paired
  // limbs both shapes share), so that one long unpaired branch (a tail) does not rescale the rest.
  std::vector<double> td_max(S.structure.core_paths.size(), 0.0), td_paired(S.structure.core_paths.size(), 0.0);
  std::vector<int> paired_count(S.structure.core_paths.size(), 0);
  for (int i = 0; i < N; ++i)
    if (S.structure.core_of[i] >= 0 && std::isfinite(S.structure.trunk_distance[i])) {
      const int c = S.structure.core_of[i];
      td_max[c] = std::max(td_max[c], S.structure.trunk_distance[i]);
      if (S.feature_of_node[i] >= 0 && S.symmetry.partner_of(i) >= 0) {
        td_paired[c] = std::max(td_paired[c], S.structure.trunk_distance[i]);
        ++paired_count[c];
      }
    }
  // Paired features count twice (both members of a pair).
  if (opt.trunk_by_paired)
    for (size_t c = 0; c < td_max.size(); ++c)
      if (td_paired[c] > 0 && paired_count[c] >= 2 * opt.trunk_min_pairs) td_max[c] = td_paired[c];
  // Share of the skeleton's length that lies on core paths (the trunk test compares trunk
  // distances only between shapes whose cores are comparable).
  {
    double core_len = 0.0, total_len = 0.0;
    for (int e = 0; e < sk.n_edges(); ++e) total_len += skeleton_edge_length(sk, e);
    for (const auto& path : S.structure.core_paths)
      for (size_t k = 1; k < path.size(); ++k)
        core_len += (sk.positions.row(path[k]) - sk.positions.row(path[k - 1])).norm();
    S.core_share = total_len > 0 && !S.structure.core_paths.empty() ? core_len / total_len : kNaN;
  }
  S.centricity.resize(F);
  S.trunk.resize(F);
  S.part.resize(F);
  S.part_share.resize(F);
  const double longest_part = *std::max_element(part_len.begin(), part_len.end());
  S.partner.assign(F, -1);
  S.symmetry_core.assign(F, -1);
  S.group.assign(F, -1);
  S.core_feature.assign(F, -1);
  S.closest_junction.assign(F, -1);
  for (int f = 0; f < F; ++f) {
    const int v = S.features[f].node;
    const int p = S.structure.part[v];
    S.part[f] = p;
    S.part_share[f] = longest_part > 0 ? part_len[p] / longest_part : 1.0;
    const double norm = part_max[p];
    S.centricity[f] = norm > 0 ? cent[v] / norm : 0.0;
    const int core = S.structure.core_of[v];
    S.trunk[f] = (core >= 0 && td_max[core] > 0 && std::isfinite(S.structure.trunk_distance[v]))
                     ? S.structure.trunk_distance[v] / td_max[core]
                     : kNaN;
    const int pn = S.symmetry.partner_of(v);
    if (pn >= 0) S.partner[f] = S.feature_of_node[pn];
    if (S.symmetry.symmetry_core[v] >= 0) S.symmetry_core[f] = S.feature_of_node[S.symmetry.symmetry_core[v]];
    S.group[f] = S.symmetry.group_of[v];
    double best_core = std::numeric_limits<double>::infinity(), best_j = best_core;
    for (int c : S.structure.core_nodes)
      if (G(v, c) < best_core && S.feature_of_node[c] >= 0) {
        best_core = G(v, c);
        S.core_feature[f] = S.feature_of_node[c];
      }
    for (int g = 0; g < F; ++g) {
      const int w = S.features[g].node;
      if (g == f || sk.kind[w] != NodeKind::Junction) continue;
      if (G(v, w) < best_j) {
        best_j = G(v, w);
        S.closest_junction[f] = g;
      }
    }
  }
  // Path lengths and mean path radii between features (without weak connecters).
  S.path_length = Eigen::MatrixXd::Constant(F, F, std::numeric_limits<double>::infinity());
  S.path_radius = Eigen::MatrixXd::Constant(F, F, kNaN);
  for (int f = 0; f < F; ++f) {
    const int v = S.features[f].node;
    const SkeletonPathTree tree = skeleton_shortest_path_tree(sk, {v}, weak);
    for (int g = 0; g < F; ++g) {
      const int w = S.features[g].node;
      if (!std::isfinite(tree.distance[w])) continue;
      const int p = S.structure.part[v];
      S.path_length(f, g) = tree.distance[w] / part_len[p];
      double rs = 0;
      int rc = 0;
      for (int x = w; x >= 0; x = tree.parent[x]) {
        rs += sk.radius[x];
        ++rc;
      }
      S.path_radius(f, g) = rc ? rs / rc / part_rad[p] : kNaN;
    }
  }
  t_meas.stop();
  report_progress(opt.progress, "prepare", 0.5);

  // Least-squares MDS per sub-skeleton.
  {
    ScopedStageTimer t(S.timings, "mds");
    S.embedding = embed_skeleton(sk, weak, opt.embedding);
  }
  report_progress(opt.progress, "prepare", 0.7);

  // Surface distances of the feature points, IC table, orientation frames (on `surface`, see above;
  // feature points go through the decimation's map).
  auto surface_vertex = [&](int v) { return on_surface.empty() ? v : on_surface[v]; };
  ScopedStageTimer t_geo(S.timings, "surface_geodesics");
  const HeatMethodSolver heat(*surface);
  std::vector<int> sources(F);
  for (int f = 0; f < F; ++f) sources[f] = surface_vertex(S.features[f].surface_vertex);
  const Eigen::MatrixXd D = heat.distances(sources);
  S.distance_profile = distance_profiles(*surface, D, opt.profile);
  t_geo.stop();
  {
    ScopedStageTimer t(S.timings, "ic_table");
    S.ic = std::make_shared<IntersectionConfiguration>(*surface, D, opt.ic);
  }
  report_progress(opt.progress, "prepare", 0.9);
  {
    ScopedStageTimer t(S.timings, "orientation");
    double inconsistent = 0, volume = 0;
    check_orientation(mesh, inconsistent, volume);
    S.oriented = inconsistent <= 0.01;
    S.orientation_flipped = volume < 0;
    if (!S.oriented)
      S.messages.push_back("surface orientation is inconsistent (" + std::to_string(int(100 * inconsistent)) +
                           "% of edges): orientation test disabled for this shape");
    if (S.orientation_flipped) S.messages.push_back("mesh faces point inwards: orientation flipped");
    // Handedness of triples of END features in the oriented canonical form. Junction surface
    // vertices are not corresponding points (front or back of the torso), so triples with a
    // junction are left at 0 (not used by the test).
    std::vector<int> ends;
    for (int f = 0; f < F; ++f)
      if (S.features[f].kind == NodeKind::End) ends.push_back(f);
    S.orientation_node.assign(F, false);
    for (int f : ends) S.orientation_node[f] = true;
    // One canonical form per large enough mesh component; a triple has a handedness only when its
    // three points lie in one decided form.
    std::vector<OrientedCanonicalForm> forms;
    std::vector<int> form_of(surface->n_vertices(), -1);
    if (S.oriented) {
      std::vector<int> points;
      for (int f : ends) points.push_back(surface_vertex(S.features[f].surface_vertex));
      forms = oriented_canonical_forms(*surface, heat, opt.canonical_form, opt.orientation_component_share, points);
      for (size_t k = 0; k < forms.size(); ++k) {
        for (int v = 0; v < surface->n_vertices(); ++v)
          if (forms[k].in_component[v]) form_of[v] = static_cast<int>(k);
        if (!forms[k].decided)
          S.messages.push_back(std::string("orientation test silent for ") +
                               (k == 0 ? "this shape" : "mesh component " + std::to_string(k + 1) + " (by area)") +
                               ": its canonical form could not be oriented (volume ratio " +
                               std::to_string(forms[k].volume_ratio).substr(0, 4) + ")");
      }
    }
    // Roots of the end features' limbs, for `root_handedness` (see PreparedShape).
    std::vector<Eigen::Vector3d> root(F, Eigen::Vector3d::Constant(kNaN));
    Eigen::Vector3d root_origin = Eigen::Vector3d::Zero();
    S.canonical_form_decided = !forms.empty();
    for (const auto& form : forms) S.canonical_form_decided = S.canonical_form_decided && form.decided;
    {
      int count = 0;
      for (int c : S.structure.core_nodes) {
        root_origin += sk.positions.row(c).transpose();
        ++count;
      }
      if (count == 0)
        for (int f = 0; f < F; ++f)
          if (S.features[f].kind == NodeKind::Junction) {
            root_origin += sk.positions.row(S.features[f].node).transpose();
            ++count;
          }
      if (count > 0) root_origin /= count;
      for (const auto& L : S.symmetry.links) {
        if (!L.central() || L.nodes.size() < 2) continue;
        for (const bool end_at_to : {true, false}) {
          const int e = end_at_to ? L.to : L.from, j = end_at_to ? L.from : L.to;
          const int f = S.feature_of_node[e];
          if (f < 0 || S.features[f].kind != NodeKind::End || sk.kind[j] != NodeKind::Junction) continue;
          const SkeletonLink from_j = end_at_to ? L : reversed_link(L);
          const double reach = std::min(2.0 * sk.radius[j], 0.5 * from_j.length);
          size_t i = 1;
          while (i + 1 < from_j.nodes.size() && from_j.arc[i] < reach) ++i;
          root[f] = sk.positions.row(from_j.nodes[i]).transpose();
        }
      }
    }
    auto root_chirality = [&](int a, int b, int c) {
      if (!root[a].allFinite() || !root[b].allFinite() || !root[c].allFinite()) return 0.0;
      const Eigen::Vector3d pa = root[a] - root_origin, pb = root[b] - root_origin, pc = root[c] - root_origin;
      const double scale = pa.norm() * pb.norm() * pc.norm();
      const double d = scale > 0 ? pa.dot(pb.cross(pc)) / scale : 0.0;
      return std::isfinite(d) ? d : 0.0;
    };
    S.handedness.assign(static_cast<size_t>(F) * F * F, 0.0);
    S.root_handedness.assign(static_cast<size_t>(F) * F * F, 0.0);
    // All six orderings of a triple: even permutations keep the sign, odd ones flip it.
    auto put_triple_in = [&](std::vector<double>& table, int a, int b, int c, double h) {
      auto put = [&](int x, int y, int z, double v) { table[(static_cast<size_t>(x) * F + y) * F + z] = v; };
      put(a, b, c, h);
      put(b, c, a, h);
      put(c, a, b, h);
      put(b, a, c, -h);
      put(a, c, b, -h);
      put(c, b, a, -h);
    };
    auto put_triple = [&](int a, int b, int c, double h) { put_triple_in(S.handedness, a, b, c, h); };
    auto thresholded = [&](double h) {
      return std::abs(h) < opt.orientation_min_chirality ? 0.0 : h / opt.orientation_min_chirality;
    };
    for (size_t i = 0; i < ends.size(); ++i)
      for (size_t j = i + 1; j < ends.size(); ++j)
        for (size_t k = j + 1; k < ends.size(); ++k) {
          const int fa = ends[i], fb = ends[j], fc = ends[k];
          put_triple_in(S.root_handedness, fa, fb, fc, thresholded(root_chirality(fa, fb, fc)));
          // Chirality in the oriented canonical form; below the threshold or not the same in the
          // check forms: 0 (not used), else scaled so that it passes the search's confidence check.
          const int va = surface_vertex(S.features[fa].surface_vertex),
                    vb = surface_vertex(S.features[fb].surface_vertex),
                    vc = surface_vertex(S.features[fc].surface_vertex);
          const int form = form_of[va];
          double h = form >= 0 && form_of[vb] == form && form_of[vc] == form && forms[form].decided
                         ? stable_canonical_chirality(forms[form], va, vb, vc)
                         : 0.0;
          h = thresholded(h);
          if (S.orientation_flipped) h = -h;
          put_triple(fa, fb, fc, h);
        }
  }
  // The limbs' sides from their distal bends: skeleton positions only, so neither the surface
  // orientation nor the canonical forms play a part.
  S.limb_bend = limb_bend_chirality(sk, S.features, S.partner);
  S.side_relation = side_relations(sk, S.features, main_axis_partners(S));
  report_progress(opt.progress, "prepare", 1.0);
  return S;
}

}  // namespace symcorr
