#include "symcorr/io/match_json.h"

#include <nlohmann/json.hpp>

#include <fstream>

#include "symcorr/core/exceptions.h"
#include "symcorr/io/atomic_file.h"

namespace symcorr {

using nlohmann::json;

namespace {

json shape_json(const PreparedShape& S, const std::string& mesh) {
  json j;
  j["mesh"] = mesh;
  j["vertex_count"] = S.mesh.n_vertices();
  json feats = json::array();
  for (int f = 0; f < S.n_features(); ++f) {
    const FeatureNode& fn = S.features[f];
    const auto p = S.skeleton.positions.row(fn.node);
    feats.push_back({{"id", f},
                     {"kind", node_kind_name(fn.kind)},
                     {"position", {p[0], p[1], p[2]}},
                     {"surface_vertex", fn.surface_vertex},
                     {"skeleton_node", fn.node}});
  }
  j["feature_nodes"] = feats;
  json pairs = json::array();
  for (int f = 0; f < S.n_features(); ++f)
    if (S.partner[f] > f) pairs.push_back({f, S.partner[f]});
  j["symmetry_pairs"] = pairs;
  json core = json::array();
  for (int c : S.structure.core_nodes)
    if (S.feature_of_node[c] >= 0) core.push_back(S.feature_of_node[c]);
  j["core_nodes"] = core;
  json weak = json::array();
  for (const auto& w : S.structure.weak_connecters) weak.push_back({w[0], w[1]});
  j["weak_connecters"] = weak;
  json groups = json::array();
  for (const auto& g : S.symmetry.groups) {
    json ids = json::array();
    for (int v : g)
      if (S.feature_of_node[v] >= 0) ids.push_back(S.feature_of_node[v]);
    groups.push_back(ids);
  }
  j["symmetry_groups"] = groups;
  json axes = json::array();
  for (const auto& a : S.symmetry.axes) axes.push_back(a);
  j["core_paths"] = axes;  // skeleton node sequences
  j["oriented"] = S.oriented;
  j["messages"] = S.messages;
  json t = json::object();
  for (const auto& e : S.timings.entries) t[e.first] = e.second;
  j["timings_ms"] = t;
  return j;
}

}  // namespace

std::string match_to_json(const PreparedShape& P, const PreparedShape& Q, const MatchResult& r,
                          const std::string& sm, const std::string& tm, const std::string& mode, int indent,
                          const DenseMap* dense, const std::string& dense_unavailable) {
  json j;
  j["format"] = "symcorr.match/1";
  j["mode"] = mode;
  j["source"] = shape_json(P, sm);
  j["target"] = shape_json(Q, tm);
  json matches = json::array();
  for (const auto& m : r.matches) matches.push_back({{"source", m.source}, {"target", m.target}, {"score", m.score}});
  j["matches"] = matches;
  if (!r.reason.empty()) j["reason"] = r.reason;
  json pruned = json::object();
  for (int t = 0; t < kPruneTestCount; ++t) pruned[prune_test_name(static_cast<PruneTest>(t))] = r.search.pruned[t];
  j["stats"] = {{"tree_nodes_visited", r.search.visited}, {"pruned", pruned},     {"leaves", r.search.leaves}, {"icd_terms", r.search.icd_terms}, {"work", r.search.work},
                {"budget_hit", r.search.budget_hit}, {"work_budget_hit", r.search.work_budget_hit},      {"candidates", r.candidates}, {"electors", r.electors},
                {"sa_iterations", r.sa.iterations},       {"sa_accepted", r.sa.accepted},
                {"sa_initial_paths", r.sa.initial_paths}, {"sa_work", r.sa.work}, {"icd", r.sa.icd},
                {"orientation_agree", r.orientation_agree}, {"orientation_disagree", r.orientation_disagree},
                {"root_agree", r.root_agree}, {"root_disagree", r.root_disagree},
                {"limb_agree", r.limb_agree}, {"limb_disagree", r.limb_disagree},
                {"sides_undecided", r.sides_undecided}};
  j["messages"] = r.messages;
  json t = json::object();
  for (const auto& e : r.timings.entries) t[e.first] = e.second;
  j["timings_ms"] = t;
  if (dense) {
    json vm = json::array();
    const SurfaceMap& m = dense->to_target;
    for (size_t v = 0; v < m.face.size(); ++v) {
      if (m.face[v] < 0) {
        vm.push_back(nullptr);
        continue;
      }
      const auto i = static_cast<Eigen::Index>(v);
      vm.push_back({m.face[v], m.barycentric(i, 0), m.barycentric(i, 1), m.barycentric(i, 2)});
    }
    j["vertex_map"] = std::move(vm);
    json t = json::object();
    for (const auto& [name, ms] : dense->timings.entries) t[name] = ms;
    j["dense_timings_ms"] = std::move(t);
  } else if (!dense_unavailable.empty()) {
    j["vertex_map"] = nullptr;
    j["messages"].push_back(dense_unavailable);
  }
  return j.dump(indent);
}

void write_match_json(const std::string& path, const std::string& text) {
  AtomicFileWriter file(path);
  std::ostream& os = file.stream();
  os << text << '\n';
  file.commit();
}

}  // namespace symcorr
