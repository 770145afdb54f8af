#include "symcorr/diagnosis/structure_diagnosis.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "symcorr/features/skeleton_links.h"
#include "symcorr/shapes/procedural.h"
#include "symcorr/skeleton/extract_skeleton.h"

using namespace symcorr;

namespace {

StructureInfo diagnose(const Skeleton& s, SymmetryInfo* sym_out = nullptr) {
  std::vector<bool> f(s.n_nodes());
  for (int i = 0; i < s.n_nodes(); ++i) f[i] = s.kind[i] != NodeKind::Regular;
  const SymmetryInfo sym = detect_symmetry(s, f);
  if (sym_out) *sym_out = sym;
  return diagnose_structure(s, sym, f);
}

}  // namespace

TEST(StructureDiagnosisTest, plain_humanoid_has_core_nodes_and_no_weak_connecter) {
  const Skeleton s = extract_skeleton(make_humanoid()).skeleton;
  const StructureInfo st = diagnose(s);
  EXPECT_EQ(st.core_nodes.size(), 2u);  // hips and shoulders
  EXPECT_TRUE(st.weak_connecters.empty());
  EXPECT_EQ(st.n_parts, 1);
  for (int v = 0; v < s.n_nodes(); ++v) EXPECT_EQ(st.core_of[v], 0);
}

TEST(StructureDiagnosisTest, separate_prop_is_cut_off_by_a_weak_connecter) {
  TriangleMesh human = make_humanoid(), stick = make_stick(1.0, 0.05);
  for (int i = 0; i < stick.n_vertices(); ++i) {
    const Eigen::RowVector3d p = stick.V.row(i);
    stick.V.row(i) << 1.0 + p[1], -0.3 + p[2], 0.6 + p[0];
  }
  const TriangleMesh m = merge_meshes({human, stick});
  const Skeleton s = extract_skeleton(m).skeleton;
  const StructureInfo st = diagnose(s);
  ASSERT_GE(st.weak_connecters.size(), 1u);
  EXPECT_EQ(st.n_parts, 2);
  // The prop's nodes form their own sub-skeleton.
  for (int v = 0; v < s.n_nodes(); ++v)
    EXPECT_EQ(st.part[v] == st.part[s.vertex_node[0]], s.node_component[v] == 0) << "node " << v;
}

TEST(StructureDiagnosisTest, core_loop_is_broken_by_genus_reduction) {
  // Humanoid whose hands touch its hips: fuse a bar from each hand to its thigh (both sides, so that
  // the body keeps its mirror symmetry and its symmetry axis: the loops then run through core nodes).
  std::vector<Primitive> prims = humanoid_primitives();
  TriangleMesh plain = make_humanoid();
  const Skeleton s0 = extract_skeleton(plain).skeleton;
  int hand = -1;
  for (int i = 0; i < s0.n_nodes(); ++i)
    if (s0.kind[i] == NodeKind::End && s0.positions(i, 2) > 0.5 && s0.positions(i, 2) < 1.4 &&
        s0.positions(i, 0) > 0.3)
      hand = i;
  ASSERT_GE(hand, 0);
  const Eigen::Vector3d h = s0.positions.row(hand).transpose();
  prims.push_back(Primitive::capsule(h, Eigen::Vector3d(0.2, h[1], 0.75), 0.05));
  prims.push_back(Primitive::capsule(Eigen::Vector3d(-h[0], h[1], h[2]), Eigen::Vector3d(-0.2, h[1], 0.75), 0.05));
  const TriangleMesh glued = mesh_from_primitives(prims);
  const Skeleton s = extract_skeleton(glued).skeleton;
  ASSERT_GE(skeleton_cycle_count(s), 1);
  const StructureInfo st = diagnose(s);
  EXPECT_GE(st.gluing_points.size(), 1u);
  // After removing the weak connecters the loop through the core is gone.
  Skeleton cut = s;
  cut.edges.clear();
  for (int e = 0; e < s.n_edges(); ++e)
    if (!st.weak_edge[e]) cut.edges.push_back(s.edges[e]);
  normalize_skeleton(cut);
  EXPECT_LT(skeleton_cycle_count(cut), skeleton_cycle_count(s));
}

namespace {

// Hand-made skeleton: a vertical core c0–c1–head, two arms from c1 to hands a (left) and b
// (right). Both hands have two finger ends; the left hand has a third link to a knuckle
// junction with two more fingers (a dead-end subtree the right hand lacks).
struct TwoHands {
  Skeleton s;
  int c0 = 0, c1 = 1, head = 2, a = 3, b = 4, knuckle = 9;
  TwoHands() {
    const double P[][3] = {{0, 0, 0},      {0, 0, 1},      {0, 0, 1.5},     {-1, 0, 1},       {1, 0, 1},
                           {-1.3, 0, 1.1}, {-1.3, 0, 0.9}, {1.3, 0, 1.1},   {1.3, 0, 0.9},    {-1.0, 0, 0.4},
                           {-1.1, 0, 0.3}, {-0.9, 0, 0.3}};
    const int n = 12;
    s.positions.resize(n, 3);
    for (int i = 0; i < n; ++i) s.positions.row(i) << P[i][0], P[i][1], P[i][2];
    s.radius = Eigen::VectorXd::Constant(n, 0.05);
    s.edges = {{0, 1}, {1, 2}, {1, 3}, {1, 4}, {3, 5}, {3, 6}, {4, 7}, {4, 8}, {3, 9}, {9, 10}, {9, 11}};
    normalize_skeleton(s);
  }
  SymmetryInfo symmetry() const {
    std::vector<bool> f(s.n_nodes());
    for (int i = 0; i < s.n_nodes(); ++i) f[i] = s.kind[i] != NodeKind::Regular;
    SymmetryInfo sym;
    sym.links = skeleton_links(s, f);
    sym.axes = {{c0, c1, head}};
    sym.pairs = {{a, b}};
    sym.partner.assign(s.n_nodes(), -1);
    sym.symmetry_core.assign(s.n_nodes(), -1);
    sym.partner[a] = b;
    sym.partner[b] = a;
    sym.symmetry_core[a] = sym.symmetry_core[b] = c1;
    sym.symmetry_found = true;
    return sym;
  }
};

}  // namespace

TEST(StructureDiagnosisTest, point_axis_at_a_hand_does_not_cut_the_arm_off) {
  TwoHands t;
  SymmetryInfo sym = t.symmetry();
  sym.pairs.clear();  // scoping only
  sym.axes.push_back({t.knuckle});  // a single-node axis (fingers symmetric about the knuckle)
  std::vector<bool> f(t.s.n_nodes(), true);
  const StructureInfo major_only = diagnose_structure(t.s, sym, f);
  EXPECT_TRUE(major_only.weak_connecters.empty());
  EXPECT_EQ(major_only.n_parts, 1);
  for (int v = 0; v < t.s.n_nodes(); ++v) EXPECT_EQ(major_only.core_of[v], 0) << "node " << v;
  // The knuckle is still a core node (trunk distances are measured to it).
  EXPECT_NE(std::find(major_only.core_nodes.begin(), major_only.core_nodes.end(), t.knuckle),
            major_only.core_nodes.end());
  DiagnosisOptions every_axis;
  every_axis.min_scoping_core_share = 0.0;  // thesis wording: every core path dominates
  const StructureInfo all = diagnose_structure(t.s, sym, f, every_axis);
  EXPECT_GE(all.weak_connecters.size(), 1u);
  EXPECT_GE(all.n_parts, 2);
}

TEST(StructureDiagnosisTest, unity_adjusting_keeps_a_dead_end_extra_subtree) {
  TwoHands t;
  const SymmetryInfo sym = t.symmetry();
  std::vector<bool> f(t.s.n_nodes(), true);
  const StructureInfo st = diagnose_structure(t.s, sym, f);
  EXPECT_TRUE(st.weak_connecters.empty());
  EXPECT_TRUE(st.gluing_points.empty());
  EXPECT_EQ(st.n_parts, 1);
  // Glue the knuckle subtree onto the core (a hand touching the hip): now the extra link closes
  // a loop back to the core, so it is cut at the left hand.
  TwoHands g;
  g.s.edges.push_back({0, 11});
  normalize_skeleton(g.s);
  const SymmetryInfo gsym = g.symmetry();
  std::vector<bool> gf(g.s.n_nodes(), true);
  const StructureInfo gst = diagnose_structure(g.s, gsym, gf);
  EXPECT_NE(std::find(gst.gluing_points.begin(), gst.gluing_points.end(), g.a), gst.gluing_points.end());
  bool cut_at_hand = false;
  for (const auto& w : gst.weak_connecters) cut_at_hand |= (w[0] == g.a || w[1] == g.a);
  EXPECT_TRUE(cut_at_hand);
}

// A joint edge (a prop touching the body) does not make a junction: a regular axis node with a
// joint edge to a prop is not a core node (kinds, symmetry and diagnosis all count branch degrees).
TEST(StructureDiagnosisTest, joint_edge_does_not_make_a_core_node) {
  TwoHands t;
  Skeleton s = t.s;
  const int n = s.n_nodes();
  const int mid = n, prop_a = n + 1, prop_b = n + 2;  // mid splits c0–c1; the prop hangs off it
  s.positions.conservativeResize(n + 3, 3);
  s.positions.row(mid) << 0, 0, 0.5;
  s.positions.row(prop_a) << 0.3, 0, 0.5;
  s.positions.row(prop_b) << 0.8, 0, 0.5;
  s.radius.conservativeResize(n + 3);
  s.radius.tail(3).setConstant(0.05);
  std::vector<std::array<int, 2>> edges;
  for (const auto& e : s.edges)
    if (!((e[0] == t.c0 && e[1] == t.c1) || (e[0] == t.c1 && e[1] == t.c0))) edges.push_back(e);
  edges.push_back({t.c0, mid});
  edges.push_back({mid, t.c1});
  edges.push_back({prop_a, prop_b});
  edges.push_back({mid, prop_a});  // the joint edge
  s.edges = edges;
  s.edge_is_joint.assign(s.edges.size(), false);
  s.edge_is_joint.back() = true;
  normalize_skeleton(s);
  ASSERT_EQ(s.kind[mid], NodeKind::Regular);  // kinds ignore joint edges
  SymmetryInfo sym = t.symmetry();
  sym.links = skeleton_links(s, std::vector<bool>(s.n_nodes(), false));
  sym.axes = {{t.c0, mid, t.c1, t.head}};
  sym.partner.resize(s.n_nodes(), -1);
  sym.symmetry_core.resize(s.n_nodes(), -1);
  std::vector<bool> f(s.n_nodes());
  for (int i = 0; i < s.n_nodes(); ++i) f[i] = s.kind[i] != NodeKind::Regular;
  const StructureInfo st = diagnose_structure(s, sym, f);
  EXPECT_EQ(std::count(st.core_nodes.begin(), st.core_nodes.end(), mid), 0);
  EXPECT_EQ(std::count(st.core_nodes.begin(), st.core_nodes.end(), t.c1), 1);
}

namespace {

// Hand-made ant-like skeleton: a body chain of junctions j0–j1–j2–j3 along x, each with a leg on
// either side; with `middle`, a junction m with a side branch sits between j1 and j2.
// The symmetry axes are {j0, j1} and {j2, j3}: the axis broke at the link between them.
struct BrokenAxis {
  Skeleton s;
  SymmetryInfo sym;
  explicit BrokenAxis(bool middle) {
    std::vector<Eigen::RowVector3d> P;
    for (int j = 0; j < 4; ++j) P.push_back({double(j), 0, 0});  // 0..3 body junctions
    for (int j = 0; j < 4; ++j) {
      P.push_back({double(j), 1, 0});
      P.push_back({double(j), -1, 0});
    }  // 4..11 legs
    s.edges = {{0, 1}, {2, 3}};
    for (int j = 0; j < 4; ++j) {
      s.edges.push_back({j, 4 + 2 * j});
      s.edges.push_back({j, 5 + 2 * j});
    }
    if (middle) {
      P.push_back({1.5, 0, 0});  // 12: junction between the axes
      P.push_back({1.5, 0, 1});  // 13: its side branch
      s.edges.push_back({1, 12});
      s.edges.push_back({12, 2});
      s.edges.push_back({12, 13});
    } else {
      s.edges.push_back({1, 2});
    }
    s.positions.resize(static_cast<int>(P.size()), 3);
    for (size_t i = 0; i < P.size(); ++i) s.positions.row(static_cast<int>(i)) = P[i];
    s.radius = Eigen::VectorXd::Constant(s.positions.rows(), 0.05);
    normalize_skeleton(s);
    std::vector<bool> f(s.n_nodes());
    for (int i = 0; i < s.n_nodes(); ++i) f[i] = s.kind[i] != NodeKind::Regular;
    sym.links = skeleton_links(s, f);
    sym.axes = {{0, 1}, {2, 3}};
    sym.partner.assign(s.n_nodes(), -1);
    sym.symmetry_core.assign(s.n_nodes(), -1);
    sym.group_of.assign(s.n_nodes(), -1);
    sym.symmetry_found = true;
  }
};

}  // namespace

TEST(StructureDiagnosisTest, two_dominating_axes_are_scoped_apart) {
  // Components scoping (thesis): two major core paths each dominate their own nodes, and the edge
  // between their domains becomes a weak connecter, whether the axes touch through one link or
  // through another junction.
  for (const bool middle : {false, true}) {
    const BrokenAxis shape(middle);
    std::vector<bool> f(shape.s.n_nodes(), true);
    const StructureInfo st = diagnose_structure(shape.s, shape.sym, f);
    EXPECT_EQ(st.weak_connecters.size(), 1u) << "middle " << middle;
    EXPECT_EQ(st.n_parts, 2) << "middle " << middle;
    EXPECT_EQ(st.core_of[0], 0);
    EXPECT_EQ(st.core_of[3], 1);
  }
}
