#include "symcorr/skeleton/extract_skeleton.h"

#include "symcorr/core/option_checks.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

#include "openmesh_types.h"
#include "symcorr/core/disjoint_sets.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/core/point_index.h"
#include "symcorr/core/surface_frame.h"
#include "symcorr/core/topology.h"
#include "symcorr/skeleton/decimate_tracked.h"
#include "symcorr/skeleton/fill_holes.h"
#include "symcorr/skeleton/level_set_proxy.h"

namespace symcorr {
namespace {

// A closed, single-component proxy of (part of) one input component.
struct ProxyPiece {
  TriangleMesh mesh;
  std::vector<int> from_sub;  // sub-mesh vertex -> proxy vertex (-1: not represented by this piece)
};

// Sub-mesh of the faces `faces` with compact vertex ids.
TriangleMesh extract_submesh(const TriangleMesh& mesh, const std::vector<int>& faces,
                             std::vector<int>& sub_to_global) {
  std::vector<int> g2s(mesh.n_vertices(), -1);
  sub_to_global.clear();
  TriangleMesh sub;
  sub.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(faces[i], k);
      if (g2s[v] < 0) {
        g2s[v] = static_cast<int>(sub_to_global.size());
        sub_to_global.push_back(v);
      }
      sub.F(static_cast<Eigen::Index>(i), k) = g2s[v];
    }
  sub.V.resize(static_cast<Eigen::Index>(sub_to_global.size()), 3);
  for (size_t i = 0; i < sub_to_global.size(); ++i) sub.V.row(static_cast<Eigen::Index>(i)) = mesh.V.row(sub_to_global[i]);
  sub.face_polygon.resize(faces.size());
  std::iota(sub.face_polygon.begin(), sub.face_polygon.end(), 0);
  return sub;
}

bool is_closed_manifold(const TriangleMesh& m) {
  detail::OMesh om;
  if (!detail::to_openmesh(m, om)) return false;
  for (auto heh : om.halfedges())
    if (om.is_boundary(heh)) return false;
  for (auto vh : om.vertices())
    if (om.is_isolated(vh) || !om.is_manifold(vh)) return false;
  return true;
}

// Level-set proxy, split into its components; sub vertices go to the nearest proxy vertex.
std::vector<ProxyPiece> level_set_pieces(const TriangleMesh& sub, const SkeletonOptions& opt) {
  LevelSetOptions lo;
  lo.voxel_size_ratio = opt.level_set_voxel_ratio;
  const LevelSetProxy ls = level_set_remesh(sub, lo);
  const FaceComponents comps = face_components(ls.mesh);
  std::vector<ProxyPiece> pieces(comps.count);
  std::vector<int> local(ls.mesh.n_vertices(), -1);
  for (int c = 0; c < comps.count; ++c) {
    std::vector<int> faces;
    for (int f = 0; f < ls.mesh.n_faces(); ++f)
      if (comps.face_component[f] == c) faces.push_back(f);
    std::vector<int> s2g;
    pieces[c].mesh = extract_submesh(ls.mesh, faces, s2g);
    for (size_t i = 0; i < s2g.size(); ++i) local[s2g[i]] = static_cast<int>(i);
    pieces[c].from_sub.assign(sub.n_vertices(), -1);
  }
  const PointIndex index(ls.mesh.V);
  for (int v = 0; v < sub.n_vertices(); ++v) {
    const int p = index.nearest(sub.V.row(v).transpose());
    const int c = comps.vertex_component[p];
    if (c >= 0) pieces[c].from_sub[v] = local[p];
  }
  return pieces;
}

// Progress of the whole extraction, reported as stage "skeleton". Values are
// clamped to [0, 1] and only passed on when they grow by at least `kStep` (or
// reach 1), so the callback sees a strictly increasing sequence, even when a
// component is retried on a level-set proxy.
class ProgressMeter {
 public:
  explicit ProgressMeter(const ProgressCallback& cb) : cb_(cb) {}
  void report(double f) {
    if (!cb_) return;
    f = std::clamp(f, 0.0, 1.0);
    if (started_ && !(f >= last_ + kStep || (f == 1.0 && last_ < 1.0))) return;
    started_ = true;
    last_ = f;
    cb_("skeleton", f);
  }
  // Reporter for the sub-range [a, b] of the whole extraction (empty when no callback is set).
  std::function<void(double)> range(double a, double b) {
    if (!cb_) return {};
    return [this, a, b](double f) { report(a + (b - a) * std::clamp(f, 0.0, 1.0)); };
  }

 private:
  static constexpr double kStep = 0.005;
  const ProgressCallback& cb_;
  bool started_ = false;
  double last_ = 0.0;
};

// Shares of one component's progress range: proxy, then the pieces (decimation,
// then contraction), then clean-up. Shares of the whole run: the components
// (in proportion to their face counts), then joining and the map refinement.
constexpr double kProxyShare = 0.1, kCleanupShare = 0.05, kDecimateShareOfPiece = 0.4;
constexpr double kComponentsShare = 0.95, kJoinShare = 0.02;

// Skeleton of one proxy piece; vertex_node is sized to the whole input mesh (-1 elsewhere).
// `progress` (may be empty) gets the piece's own progress in [0, 1].
Skeleton skeletonize_piece(const ProxyPiece& piece, const std::vector<int>& sub_to_global,
                           const TriangleMesh& mesh, int component, const SkeletonOptions& opt,
                           StageTimings& timings, int& proxy_vertices,
                           const std::function<void(double)>& progress) {
  std::function<void(double)> dec_progress, mcf_progress;
  if (progress) {
    dec_progress = [&progress](double f) { progress(kDecimateShareOfPiece * f); };
    mcf_progress = [&progress](double f) { progress(kDecimateShareOfPiece + (1.0 - kDecimateShareOfPiece) * f); };
  }
  ScopedStageTimer t_dec(timings, "decimate");
  const DecimatedMesh dec =
      decimate_tracked(piece.mesh, opt.proxy_target_vertices, opt.decimation_max_aspect, dec_progress);
  t_dec.stop();
  if (dec_progress) dec_progress(1.0);
  proxy_vertices += dec.mesh.n_vertices();
  ScopedStageTimer t_mcf(timings, "contract");
  const RawSkeleton raw = mean_curvature_skeleton(dec.mesh, opt.mcf, mcf_progress);
  t_mcf.stop();

  ScopedStageTimer t_map(timings, "map_vertices");
  Skeleton s;
  s.positions = raw.positions;
  s.edges = raw.edges;
  s.node_component.assign(raw.positions.rows(), component);
  std::vector<int> node_of(dec.mesh.n_vertices(), -1);
  for (size_t n = 0; n < raw.node_vertices.size(); ++n)
    for (int v : raw.node_vertices[n])
      if (v >= 0 && v < dec.mesh.n_vertices()) node_of[v] = static_cast<int>(n);
  const PointIndex nodes(raw.positions);
  s.vertex_node.assign(mesh.n_vertices(), -1);
  for (size_t sv = 0; sv < piece.from_sub.size(); ++sv) {
    const int pv = piece.from_sub[sv];
    if (pv < 0) continue;
    const int dv = dec.vertex_map[pv];
    int node = dv >= 0 ? node_of[dv] : -1;
    const int g = sub_to_global[sv];
    if (node < 0) node = nodes.nearest(mesh.V.row(g).transpose());
    s.vertex_node[g] = node;
  }
  normalize_skeleton(s);
  return s;
}

// Append `piece` to `all` (node ids offset).
void append_skeleton(Skeleton& all, const Skeleton& piece) {
  const int off = all.n_nodes();
  RowMatrixX3d pos(off + piece.n_nodes(), 3);
  pos << all.positions, piece.positions;
  all.positions = std::move(pos);
  for (size_t e = 0; e < piece.edges.size(); ++e) {
    all.edges.push_back({piece.edges[e][0] + off, piece.edges[e][1] + off});
    all.edge_is_joint.push_back(piece.edge_is_joint.empty() ? false : bool(piece.edge_is_joint[e]));
  }
  all.node_component.insert(all.node_component.end(), piece.node_component.begin(), piece.node_component.end());
  if (all.vertex_node.empty()) all.vertex_node.assign(piece.vertex_node.size(), -1);
  for (size_t v = 0; v < piece.vertex_node.size(); ++v)
    if (piece.vertex_node[v] >= 0) all.vertex_node[v] = piece.vertex_node[v] + off;
}

// Connect the skeleton's connected parts by a minimum spanning tree of their closest node pairs.
int join_parts(Skeleton& s) {
  const int n = s.n_nodes();
  std::vector<int> part(n, -1);
  const auto adj = skeleton_adjacency(s);
  int parts = 0;
  for (int i = 0; i < n; ++i) {
    if (part[i] >= 0) continue;
    std::vector<int> stack = {i};
    part[i] = parts;
    while (!stack.empty()) {
      const int x = stack.back();
      stack.pop_back();
      for (int y : adj[x])
        if (part[y] < 0) {
          part[y] = parts;
          stack.push_back(y);
        }
    }
    ++parts;
  }
  if (parts <= 1) return 0;
  // Closest node pair between every two parts.
  struct Link {
    double d;
    int a, b;
  };
  std::vector<Link> best(parts * parts, {std::numeric_limits<double>::infinity(), -1, -1});
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      if (part[a] == part[b]) continue;
      const int pa = std::min(part[a], part[b]), pb = std::max(part[a], part[b]);
      const double d = (s.positions.row(a) - s.positions.row(b)).norm();
      Link& l = best[pa * parts + pb];
      if (d < l.d) l = {d, a, b};
    }
  std::vector<std::tuple<double, int, int, int, int>> cand;
  for (int pa = 0; pa < parts; ++pa)
    for (int pb = pa + 1; pb < parts; ++pb) {
      const Link& l = best[pa * parts + pb];
      if (l.a >= 0) cand.emplace_back(l.d, pa, pb, l.a, l.b);
    }
  std::sort(cand.begin(), cand.end());
  DisjointSets sets(parts);
  int added = 0;
  for (const auto& [d, pa, pb, a, b] : cand) {
    if (!sets.unite(pa, pb)) continue;
    s.edges.push_back({std::min(a, b), std::max(a, b)});
    s.edge_is_joint.push_back(true);
    ++added;
  }
  return added;
}

}  // namespace

namespace {

SkeletonResult extract_skeleton_normalized(const TriangleMesh& mesh, const SkeletonOptions& opt);

/// Grid of the working copy: 2^-20 of the bounding-box diagonal.
constexpr double kQuantization = 1.0 / (1 << 20);

}  // namespace

void validate_options(const SkeletonOptions& o) {
  check_option_above("max_triangle_angle_deg", o.mcf.max_triangle_angle_deg, 60, 180);
  check_option_above("min_edge_length_ratio", o.mcf.min_edge_length_ratio, 0, 0.5);
  check_option_above("quality_speed_tradeoff", o.mcf.quality_speed_tradeoff, 0, 1e6);
  check_option_above("medially_centered_speed_tradeoff", o.mcf.medially_centered_speed_tradeoff, 0, 1e6);
  check_option_above("area_variation_factor", o.mcf.area_variation_factor, 0, 1);
  check_option("max_iterations", o.mcf.max_iterations, 1, 100000);
  check_option("merge_length_ratio", o.cleanup.merge_length_ratio, 0, 1);
  check_option("spur_length_ratio", o.cleanup.spur_length_ratio, 0, 1);
  check_option("spur_radius_factor", o.cleanup.spur_radius_factor, 0, 100);
  check_option("junction_merge_factor", o.cleanup.junction_merge_factor, 0, 100);
  if (o.proxy_target_vertices != 0) check_option("proxy_target_vertices (0 = never)", o.proxy_target_vertices, 100, 1e8);
  check_option("decimation_max_aspect", o.decimation_max_aspect, 1, 1e6);
  check_option("max_hole_edges", o.max_hole_edges, 0, 1e9);
  check_option_above("level_set_voxel_ratio", o.level_set_voxel_ratio, 0, 0.5);
  check_option("min_component_area_ratio", o.min_component_area_ratio, 0, 1);
  if (o.max_input_vertices != 0) check_option("max_input_vertices (0 = never)", o.max_input_vertices, 1000, 1 << 30);
}

SkeletonResult extract_skeleton(const TriangleMesh& mesh, const SkeletonOptions& opt) {
  validate_options(opt);
  if (opt.max_input_vertices > 0 && mesh.n_vertices() > opt.max_input_vertices) {
    const MeshReport report = validate_mesh(mesh);  // throws on unusable input
    DecimatedMesh copy;
    const auto start = std::chrono::steady_clock::now();
    try {
      copy = decimate_tracked_frame_free(mesh, opt.max_input_vertices / 2, opt.decimation_max_aspect);
    } catch (const TopologyError&) {
      copy.mesh.V.resize(0, 3);  // not manifold: extracted from the whole mesh below, only slower
    }
    if (copy.mesh.n_vertices() > 0) {
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      SkeletonOptions inner = opt;
      inner.max_input_vertices = 0;
      SkeletonResult res = extract_skeleton(copy.mesh, inner);
      std::vector<int> node(mesh.n_vertices());
      for (int v = 0; v < mesh.n_vertices(); ++v) node[v] = res.skeleton.vertex_node[copy.vertex_map[v]];
      res.skeleton.vertex_node = std::move(node);
      res.mesh_report = report;
      StageTimings t;
      t.add("input_decimate", ms);
      t.merge(res.timings);
      res.timings = t;
      res.messages.insert(res.messages.begin(), "extracted from a decimated copy (" +
                                                    std::to_string(copy.mesh.n_vertices()) + " of " +
                                                    std::to_string(mesh.n_vertices()) + " vertices)");
      return res;
    }
  }
  // Option canonical_frame. The contraction, the decimation and the level-set voxels react to the
  // frame and to rounding: a rotated, moved or scaled copy of a mesh gave another skeleton (CGAL's
  // cow rotated: 200 nodes instead of 226), and at tiny scales CGAL's absolute tolerances coarsen it.
  // So every extraction runs on a working copy in the surface's own frame (core/surface_frame.h),
  // in bounding-box units of that frame — (L - min corner) / diagonal — snapped to a 2^-20 grid:
  // rotated, moved and scaled copies give the same working copy (but for coordinates on a grid
  // boundary), hence the same skeleton, mapped back to the mesh's frame.
  if (!opt.canonical_frame) return extract_skeleton_normalized(mesh, opt);
  const MeshReport report = validate_mesh(mesh);  // throws on unusable input
  const double D = report.bbox_diagonal;
  if (!(D > 0.0) || !std::isfinite(D)) return extract_skeleton_normalized(mesh, opt);
  const UnitFrameCopy unit = unit_frame_copy(mesh, kQuantization);
  if (!unit.ok) return extract_skeleton_normalized(mesh, opt);
  SkeletonResult res = extract_skeleton_normalized(unit.mesh, opt);
  res.skeleton.positions = unit.to_world(res.skeleton.positions);
  res.skeleton.radius *= unit.scale;
  for (auto& c : res.components) c.area *= unit.scale * unit.scale;
  res.mesh_report = report;
  return res;
}

namespace {

SkeletonResult extract_skeleton_normalized(const TriangleMesh& mesh, const SkeletonOptions& opt) {
  SkeletonResult res;
  ScopedStageTimer t_val(res.timings, "validate");
  res.mesh_report = validate_mesh(mesh);
  const double D = res.mesh_report.bbox_diagonal;
  const double eps = kDegenerateAreaTolerance * D * D;
  std::vector<bool> keep(mesh.n_faces());
  for (int f = 0; f < mesh.n_faces(); ++f) keep[f] = !is_degenerate_face(mesh, f, eps);
  const FaceComponents comps = face_components(mesh, keep);
  const Eigen::VectorXd fa = face_areas(mesh);
  std::vector<double> comp_area(comps.count, 0.0);
  std::vector<std::vector<int>> comp_faces(comps.count);
  for (int f = 0; f < mesh.n_faces(); ++f)
    if (comps.face_component[f] >= 0) {
      comp_area[comps.face_component[f]] += fa[f];
      comp_faces[comps.face_component[f]].push_back(f);
    }
  const double total_area = std::accumulate(comp_area.begin(), comp_area.end(), 0.0);
  const int largest = static_cast<int>(std::max_element(comp_area.begin(), comp_area.end()) - comp_area.begin());
  t_val.stop();
  if (res.mesh_report.n_degenerate_faces > 0)
    res.messages.push_back(std::to_string(res.mesh_report.n_degenerate_faces) + " degenerate face(s) ignored");

  Skeleton all;
  all.vertex_node.assign(mesh.n_vertices(), -1);
  std::string first_error;
  // Debris is judged against the largest component, not the total: a mesh of many equal pieces
  // keeps them all.
  auto absorbed = [&](int c) {
    return c != largest && comp_area[c] < opt.min_component_area_ratio * comp_area[largest];
  };
  {
    int n_absorbed = 0;
    double absorbed_area = 0;
    for (int c = 0; c < comps.count; ++c)
      if (absorbed(c)) {
        ++n_absorbed;
        absorbed_area += comp_area[c];
      }
    if (n_absorbed > 0)
      res.messages.push_back(std::to_string(n_absorbed) + " of " + std::to_string(comps.count) +
                             " mesh components (" + std::to_string(100.0 * absorbed_area / total_area).substr(0, 4) +
                             "% of the area) are smaller than " + std::to_string(opt.min_component_area_ratio) +
                             " x the largest: no skeleton of their own, their vertices map to the nearest node");
  }
  // Progress range of each component: proportional to its face count.
  ProgressMeter meter(opt.progress);
  meter.report(0.0);
  std::vector<double> range_start(comps.count + 1, 0.0);
  {
    double skeletonized_faces = 0.0;
    for (int c = 0; c < comps.count; ++c)
      if (!absorbed(c)) skeletonized_faces += static_cast<double>(comp_faces[c].size());
    for (int c = 0; c < comps.count; ++c)
      range_start[c + 1] = range_start[c] + (absorbed(c) || skeletonized_faces <= 0
                                                 ? 0.0
                                                 : kComponentsShare * comp_faces[c].size() / skeletonized_faces);
  }
  for (int c = 0; c < comps.count; ++c) {
    ComponentReport rep;
    rep.faces = static_cast<int>(comp_faces[c].size());
    rep.area = comp_area[c];
    if (absorbed(c)) {
      rep.proxy = "absorbed";
      res.components.push_back(rep);
      continue;
    }
    const double c0 = range_start[c], c1 = range_start[c + 1];
    auto component_progress = [&](double f) { meter.report(c0 + (c1 - c0) * f); };
    component_progress(0.0);
    ScopedStageTimer t_proxy(res.timings, "proxy");
    std::vector<int> sub_to_global;
    const TriangleMesh sub = extract_submesh(mesh, comp_faces[c], sub_to_global);
    std::vector<ProxyPiece> pieces;
    bool use_level_set = opt.proxy_mode == ProxyMode::LevelSet;
    if (!use_level_set) {
      if (is_closed_manifold(sub)) {
        rep.proxy = "direct";
        pieces.push_back({sub, {}});
      } else {
        const HoleFillResult filled = fill_holes(sub, opt.max_hole_edges);
        if (filled.ok && is_closed_manifold(filled.mesh)) {
          rep.proxy = "holes-filled";
          pieces.push_back({filled.mesh, {}});
          res.messages.push_back("component " + std::to_string(c) + ": filled " +
                                 std::to_string(filled.holes_filled) + " hole(s)");
        } else {
          use_level_set = true;
        }
      }
      for (auto& p : pieces) {
        p.from_sub.resize(sub.n_vertices());
        std::iota(p.from_sub.begin(), p.from_sub.end(), 0);
      }
    }
    t_proxy.stop();
    std::vector<Skeleton> piece_skeletons;
    for (int attempt = 0; attempt < 2 && piece_skeletons.empty(); ++attempt) {
      try {
        if (use_level_set) {
          ScopedStageTimer t_ls(res.timings, "proxy");
          pieces = level_set_pieces(sub, opt);
          rep.proxy = "level-set";
          res.messages.push_back("component " + std::to_string(c) + ": level-set remeshed (" +
                                 std::to_string(pieces.size()) + " closed piece(s))");
        }
        component_progress(kProxyShare);
        rep.proxy_vertices = 0;
        // The pieces share the component's range between proxy and clean-up by their vertex counts.
        double piece_vertices = 0.0, before = 0.0;
        for (const auto& p : pieces) piece_vertices += p.mesh.n_vertices();
        for (const auto& p : pieces) {
          const double share = (1.0 - kProxyShare - kCleanupShare) / std::max(1.0, piece_vertices);
          const double a = kProxyShare + share * before, b = a + share * p.mesh.n_vertices();
          before += p.mesh.n_vertices();
          piece_skeletons.push_back(skeletonize_piece(p, sub_to_global, mesh, c, opt, res.timings,
                                                      rep.proxy_vertices, meter.range(c0 + (c1 - c0) * a,
                                                                                      c0 + (c1 - c0) * b)));
        }
      } catch (const Error& e) {
        piece_skeletons.clear();
        if (first_error.empty()) first_error = e.what();
        if (use_level_set) break;
        res.messages.push_back("component " + std::to_string(c) + ": " + e.what() + "; retrying on a level-set proxy");
        use_level_set = true;
      }
    }
    ScopedStageTimer t_clean(res.timings, "cleanup");
    for (Skeleton& ps : piece_skeletons) {
      const CleanupStats st = cleanup_skeleton(ps, mesh, D, opt.cleanup);
      res.cleanup.merged_nodes += st.merged_nodes;
      res.cleanup.removed_spurs += st.removed_spurs;
      res.cleanup.removed_nodes += st.removed_nodes;
      res.cleanup.merged_junctions += st.merged_junctions;
      rep.nodes += ps.n_nodes();
      append_skeleton(all, ps);
    }
    t_clean.stop();
    component_progress(1.0);
    res.components.push_back(rep);
  }
  if (all.n_nodes() == 0)
    throw TopologyError("no component of the mesh could be skeletonized" +
                        (first_error.empty() ? std::string() : ": " + first_error));

  ScopedStageTimer t_join(res.timings, "join");
  normalize_skeleton(all);
  const int joints = join_parts(all);
  if (joints > 0)
    res.messages.push_back("joined " + std::to_string(joints + 1) +
                           " skeleton parts by their closest nodes (joint edges)");
  // Vertices not covered yet (absorbed components, degenerate-only, unreferenced): nearest node.
  const PointIndex nodes(all.positions);
  for (int v = 0; v < mesh.n_vertices(); ++v)
    if (all.vertex_node[v] < 0) all.vertex_node[v] = nodes.nearest(mesh.V.row(v).transpose());
  normalize_skeleton(all);
  t_join.stop();
  meter.report(kComponentsShare + kJoinShare);
  ScopedStageTimer t_refine(res.timings, "refine_map");
  refine_vertex_node_map(all, mesh);
  update_node_radii(all, mesh);
  if (opt.cleanup.junction_merge_factor > 0 && opt.cleanup.merge_junctions_after_refinement) {
    // The clean-up judged junction paths by radii from the contraction's vertex map; the refined
    // map gives the branching regions their full radius, which can put two junctions of one
    // region within the merge distance only now.
    SkeletonCleanupOptions again;
    again.merge_length_ratio = 0;
    again.spur_length_ratio = 0;
    again.spur_radius_factor = 0;
    again.junction_merge_factor = opt.cleanup.junction_merge_factor;
    res.cleanup.merged_junctions += cleanup_skeleton(all, mesh, D, again).merged_junctions;  // radii recomputed
  }
  t_refine.stop();
  meter.report(1.0);
  res.skeleton = std::move(all);
  return res;
}

}  // namespace

}  // namespace symcorr
