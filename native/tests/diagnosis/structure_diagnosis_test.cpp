#include "symcorr/diagnosis/structure_diagnosis.h"

#include <gtest/gtest.h>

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
  // Humanoid whose right hand touches the right hip: fuse a bar from hand to hip.
  std::vector<Primitive> prims = humanoid_primitives();
  // Bar from the right hand region to the right thigh.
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
