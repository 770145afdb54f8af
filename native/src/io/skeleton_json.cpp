#include "symcorr/io/skeleton_json.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "symcorr/core/exceptions.h"
#include "symcorr/io/atomic_file.h"

namespace symcorr {

using nlohmann::json;

std::string skeleton_to_json(const Skeleton& skel, const SkeletonFileInfo& info, int indent) {
  json j;
  j["format"] = "symcorr.skeleton/1";
  if (!info.mesh.empty()) j["mesh"] = info.mesh;
  j["vertex_count"] = skel.vertex_node.size();
  json nodes = json::array();
  for (int i = 0; i < skel.n_nodes(); ++i) {
    json n;
    n["id"] = i;
    n["position"] = {skel.positions(i, 0), skel.positions(i, 1), skel.positions(i, 2)};
    n["radius"] = i < skel.radius.size() ? skel.radius[i] : 0.0;
    n["kind"] = node_kind_name(i < static_cast<int>(skel.kind.size()) ? skel.kind[i] : NodeKind::Regular);
    if (i < static_cast<int>(skel.node_component.size())) n["component"] = skel.node_component[i];
    nodes.push_back(std::move(n));
  }
  j["nodes"] = std::move(nodes);
  json edges = json::array(), joints = json::array();
  for (size_t e = 0; e < skel.edges.size(); ++e) {
    edges.push_back({skel.edges[e][0], skel.edges[e][1]});
    if (e < skel.edge_is_joint.size() && skel.edge_is_joint[e]) joints.push_back(e);
  }
  j["edges"] = std::move(edges);
  j["joint_edges"] = std::move(joints);
  j["vertex_node"] = skel.vertex_node;
  int ends = 0, junctions = 0;
  for (NodeKind k : skel.kind) {
    ends += k == NodeKind::End;
    junctions += k == NodeKind::Junction;
  }
  j["stats"] = {{"nodes", skel.n_nodes()}, {"edges", skel.n_edges()}, {"ends", ends},
                {"junctions", junctions}, {"loops", skeleton_cycle_count(skel)}};
  if (!info.timings.entries.empty()) {
    json t = json::object();
    for (const auto& e : info.timings.entries) t[e.first] = e.second;
    j["timings_ms"] = std::move(t);
  }
  return j.dump(indent);
}

namespace {

[[noreturn]] void bad(const std::string& what) { throw InvalidInputError("skeleton JSON: " + what); }

double number(const json& v, const std::string& where) {
  if (!v.is_number()) bad(where + " must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) bad(where + " is not finite");
  return d;
}

}  // namespace

namespace {

Skeleton parse_skeleton(const std::string& text, SkeletonFileInfo* info) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // syntax errors, and numbers out of range (1e999)
    bad(std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) bad("top level must be an object");
  if (!j.contains("nodes") || !j["nodes"].is_array()) bad("missing \"nodes\" array");
  if (!j.contains("edges") || !j["edges"].is_array()) bad("missing \"edges\" array");
  const json& nodes = j["nodes"];
  Skeleton s;
  const int n = static_cast<int>(nodes.size());
  if (n == 0) bad("\"nodes\" is empty");
  s.positions.resize(n, 3);
  s.radius = Eigen::VectorXd::Zero(n);
  s.node_component.assign(n, 0);
  std::map<long long, int> id_to_index;
  for (int i = 0; i < n; ++i) {
    const json& nd = nodes[i];
    const std::string where = "nodes[" + std::to_string(i) + "]";
    if (!nd.is_object()) bad(where + " must be an object");
    long long id = i;
    if (nd.contains("id")) {
      if (!nd["id"].is_number_integer()) bad(where + ".id must be an integer");
      id = nd["id"].get<long long>();
    }
    if (!id_to_index.emplace(id, i).second) bad(where + ".id " + std::to_string(id) + " is duplicated");
    if (!nd.contains("position") || !nd["position"].is_array() || nd["position"].size() != 3)
      bad(where + ".position must be [x, y, z]");
    for (int k = 0; k < 3; ++k) s.positions(i, k) = number(nd["position"][k], where + ".position");
    if (nd.contains("radius")) {
      s.radius[i] = number(nd["radius"], where + ".radius");
      if (s.radius[i] < 0) bad(where + ".radius is negative");
    }
    if (nd.contains("kind")) {
      if (!nd["kind"].is_string()) bad(where + ".kind must be a string");
      node_kind_from_name(nd["kind"].get<std::string>());  // validates the name
    }
    if (nd.contains("component") && nd["component"].is_number_integer()) s.node_component[i] = nd["component"].get<int>();
  }
  std::vector<bool> joint;
  std::vector<int> joint_ids;
  if (j.contains("joint_edges") && j["joint_edges"].is_array())
    for (const auto& v : j["joint_edges"])
      if (v.is_number_integer()) joint_ids.push_back(v.get<int>());
  const json& edges = j["edges"];
  for (size_t e = 0; e < edges.size(); ++e) {
    const std::string where = "edges[" + std::to_string(e) + "]";
    if (!edges[e].is_array() || edges[e].size() != 2 || !edges[e][0].is_number_integer() ||
        !edges[e][1].is_number_integer())
      bad(where + " must be [i, j] with integer node ids");
    int ends[2];
    for (int k = 0; k < 2; ++k) {
      auto it = id_to_index.find(edges[e][k].get<long long>());
      if (it == id_to_index.end()) bad(where + " refers to unknown node id " + std::to_string(edges[e][k].get<long long>()));
      ends[k] = it->second;
    }
    s.edges.push_back({ends[0], ends[1]});
  }
  s.edge_is_joint.assign(s.edges.size(), false);
  for (int id : joint_ids)
    if (id >= 0 && id < static_cast<int>(s.edges.size())) s.edge_is_joint[id] = true;
  if (j.contains("vertex_node")) {
    if (!j["vertex_node"].is_array()) bad("\"vertex_node\" must be an array");
    const json& vn = j["vertex_node"];
    s.vertex_node.resize(vn.size());
    for (size_t v = 0; v < vn.size(); ++v) {
      if (!vn[v].is_number_integer()) bad("vertex_node[" + std::to_string(v) + "] must be an integer");
      auto it = id_to_index.find(vn[v].get<long long>());
      if (it == id_to_index.end()) bad("vertex_node[" + std::to_string(v) + "] refers to unknown node id");
      s.vertex_node[v] = it->second;
    }
  }
  if (info && j.contains("mesh") && j["mesh"].is_string()) info->mesh = j["mesh"].get<std::string>();
  normalize_skeleton(s);  // keeps the file's radii, recomputes kinds
  validate_skeleton(s);
  return s;
}

}  // namespace

Skeleton skeleton_from_json(const std::string& text, SkeletonFileInfo* info) {
  try {
    return parse_skeleton(text, info);
  } catch (const json::exception& e) {  // a value of an unexpected type or range deep in the file
    bad(std::string("unexpected content (") + e.what() + ")");
  }
}

void write_skeleton_json(const std::string& path, const Skeleton& skel, const SkeletonFileInfo& info) {
  AtomicFileWriter file(path);
  std::ostream& os = file.stream();
  os << skeleton_to_json(skel, info) << '\n';
  file.commit();
}

Skeleton read_skeleton_json(const std::string& path, SkeletonFileInfo* info) {
  std::ifstream is(path);
  if (!is) throw IOError("cannot read '" + path + "': file does not exist or is not readable");
  std::stringstream ss;
  ss << is.rdbuf();
  try {
    return skeleton_from_json(ss.str(), info);
  } catch (const InvalidInputError& e) {
    throw InvalidInputError("'" + path + "': " + e.what());
  }
}

void write_skeleton_obj(const std::string& path, const Skeleton& skel) {
  AtomicFileWriter file(path);
  std::ostream& os = file.stream();
  os << std::setprecision(9) << "# symcorr skeleton: " << skel.n_nodes() << " nodes, " << skel.n_edges() << " edges\n";
  for (int i = 0; i < skel.n_nodes(); ++i)
    os << "v " << skel.positions(i, 0) << ' ' << skel.positions(i, 1) << ' ' << skel.positions(i, 2) << '\n';
  for (const auto& e : skel.edges) os << "l " << e[0] + 1 << ' ' << e[1] + 1 << '\n';
  file.commit();
}

}  // namespace symcorr
