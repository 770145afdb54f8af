// Skeleton model, extraction and JSON.
#include "bindings.h"
#include "symcorr/io/skeleton_json.h"
#include "symcorr/skeleton/extract_skeleton.h"

namespace symcorr::python {
namespace {

Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor> edges_array(const Skeleton& s) {
  Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor> E(s.n_edges(), 2);
  for (int e = 0; e < s.n_edges(); ++e) E.row(e) << s.edges[e][0], s.edges[e][1];
  return E;
}

std::vector<std::string> kind_names(const Skeleton& s) {
  std::vector<std::string> k;
  for (NodeKind x : s.kind) k.push_back(node_kind_name(x));
  return k;
}

py::dict timings_dict(const StageTimings& t) {
  py::dict d;
  for (const auto& e : t.entries) d[py::str(e.first)] = e.second;
  return d;
}

}  // namespace

void bind_skeleton(py::module_& m) {
  py::class_<Skeleton>(m, "Skeleton",
                       "Curve skeleton: node positions/radii/kinds, edges, and the node of every mesh vertex.")
      .def(py::init<>())
      .def_property(
          "positions", [](const Skeleton& s) { return s.positions; },
          [](Skeleton& s, const RowMatrixX3d& p) { s.positions = p; }, "#N×3 node positions")
      .def_property(
          "radius", [](const Skeleton& s) { return s.radius; }, [](Skeleton& s, const Eigen::VectorXd& r) { s.radius = r; },
          "#N node radii (local breadth)")
      .def_property_readonly("kinds", &kind_names, "#N node kinds: 'end', 'junction' or 'regular'")
      .def_property(
          "edges", &edges_array,
          [](Skeleton& s, const Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>& E) {
            s.edges.clear();
            for (Eigen::Index e = 0; e < E.rows(); ++e) s.edges.push_back({E(e, 0), E(e, 1)});
            s.edge_is_joint.assign(s.edges.size(), false);
          },
          "#E×2 node ids")
      .def_property(
          "vertex_node", [](const Skeleton& s) { return s.vertex_node; },
          [](Skeleton& s, const std::vector<int>& v) { s.vertex_node = v; }, "#V node of each mesh vertex")
      .def_property_readonly("node_component", [](const Skeleton& s) { return s.node_component; })
      .def_property(
          "joint_edges",
          [](const Skeleton& s) {
            std::vector<int> j;
            for (size_t e = 0; e < s.edge_is_joint.size(); ++e)
              if (s.edge_is_joint[e]) j.push_back(static_cast<int>(e));
            return j;
          },
          [](Skeleton& s, const std::vector<int>& j) {
            std::vector<bool> flag(s.edges.size(), false);
            for (int e : j) {
              if (e < 0 || e >= s.n_edges())
                throw InvalidInputError("joint edge " + std::to_string(e) + " out of range (" +
                                        std::to_string(s.n_edges()) + " edges)");
              flag[e] = true;
            }
            s.edge_is_joint = flag;
          },
          "edge ids of joint edges (edges that join separate mesh components); set after `edges`")
      .def_property_readonly("n_nodes", &Skeleton::n_nodes)
      .def_property_readonly("n_edges", &Skeleton::n_edges)
      .def_property_readonly("n_loops", &skeleton_cycle_count)
      .def("normalize", &normalize_skeleton, "Drop duplicate/self edges, recompute kinds.")
      .def(
          "remap", [](Skeleton& s, const py::object& V, const py::object& F) { remap_skeleton_to_mesh(s, mesh_from_arrays(V, F)); },
          py::arg("vertices"), py::arg("faces"), "Re-map mesh vertices to the (edited) nodes and recompute radii.")
      .def(
          "validate", [](const Skeleton& s, int n) { validate_skeleton(s, n); }, py::arg("n_mesh_vertices") = -1)
      .def("to_json", [](const Skeleton& s, const std::string& mesh) { return skeleton_to_json(s, {mesh, {}}); },
           py::arg("mesh") = "")
      .def_static("from_json", [](const std::string& t) { return skeleton_from_json(t); }, py::arg("text"))
      .def("__repr__", [](const Skeleton& s) {
        return "<symcorr.Skeleton " + std::to_string(s.n_nodes()) + " nodes, " + std::to_string(s.n_edges()) + " edges>";
      });

  m.def("read_skeleton", [](const py::object& p) { return read_skeleton_json(path_from(p)); }, py::arg("path"));
  m.def("write_skeleton", [](const py::object& p, const Skeleton& s, const std::string& mesh) {
        write_skeleton_json(path_from(p), s, {mesh, {}});
      }, py::arg("path"), py::arg("skeleton"), py::arg("mesh") = "");
  m.def("write_skeleton_obj", [](const py::object& p, const Skeleton& s) { write_skeleton_obj(path_from(p), s); },
        py::arg("path"), py::arg("skeleton"));

  m.def(
      "extract_skeleton",
      [](const py::object& V, const py::object& F, const std::string& proxy, int target_vertices,
         double spur_ratio, double merge_ratio, double min_component_area_ratio, bool medially_centered,
         double quality, int max_iterations, const py::object& progress, bool canonical_frame) {
        const TriangleMesh mesh = mesh_from_arrays(V, F);
        SkeletonOptions opt;
        if (proxy == "auto") opt.proxy_mode = ProxyMode::Auto;
        else if (proxy == "level-set") opt.proxy_mode = ProxyMode::LevelSet;
        else throw InvalidInputError("proxy must be 'auto' or 'level-set'");
        opt.proxy_target_vertices = target_vertices;
        opt.cleanup.spur_length_ratio = spur_ratio;
        opt.cleanup.merge_length_ratio = merge_ratio;
        opt.min_component_area_ratio = min_component_area_ratio;
        opt.mcf.is_medially_centered = medially_centered;
        opt.mcf.quality_speed_tradeoff = quality;
        opt.mcf.max_iterations = max_iterations;
        opt.canonical_frame = canonical_frame;
        opt.progress = progress_from(progress);  // also checks for Ctrl-C
        SkeletonResult res;
        {
          py::gil_scoped_release release;
          res = extract_skeleton(mesh, opt);
        }
        py::dict info;
        info["timings_ms"] = timings_dict(res.timings);
        info["messages"] = res.messages;
        info["mesh_report"] = res.mesh_report.summary();
        py::list comps;
        for (const auto& c : res.components) {
          py::dict d;
          d["faces"] = c.faces;
          d["area"] = c.area;
          d["proxy"] = c.proxy;
          d["proxy_vertices"] = c.proxy_vertices;
          d["nodes"] = c.nodes;
          comps.append(d);
        }
        info["components"] = comps;
        py::dict cleanup;
        cleanup["merged_nodes"] = res.cleanup.merged_nodes;
        cleanup["removed_spurs"] = res.cleanup.removed_spurs;
        cleanup["removed_nodes"] = res.cleanup.removed_nodes;
        cleanup["merged_junctions"] = res.cleanup.merged_junctions;
        info["cleanup"] = cleanup;
        return py::make_tuple(res.skeleton, info);
      },
      py::arg("vertices"), py::arg("faces"), py::arg("proxy") = "auto", py::arg("target_vertices") = 3000,
      py::arg("spur_ratio") = 0.01, py::arg("merge_ratio") = 0.004, py::arg("min_component_area_ratio") = 0.01,
      py::arg("medially_centered") = true, py::arg("quality") = 0.1, py::arg("max_iterations") = 500,
      py::arg("progress") = py::none(), py::arg("canonical_frame") = true,
      "Extract the curve skeleton; returns (Skeleton, info dict with timings_ms, messages, components).");
}

}  // namespace symcorr::python
