// Per-shape preparation and matching.
#include <algorithm>
#include <cmath>
#include <tuple>

#include "bindings.h"
#include "symcorr/cache/prepared_shape_cache.h"
#include "symcorr/embedding/oriented_canonical_form.h"
#include "symcorr/geodesics/heat_method.h"
#include "symcorr/io/match_json.h"
#include "symcorr/pipeline/match.h"

namespace symcorr::python {
namespace {

MatchOptions options_from(const std::string& mode, bool partial, bool orientation, bool symmetry, bool diagnosis,
                          long long max_tree_nodes, const std::vector<std::string>& disable) {
  MatchMode m;
  if (mode == "thesis") m = MatchMode::Thesis;
  else if (mode == "electors") m = MatchMode::Electors;
  else throw InvalidInputError("mode must be 'thesis' or 'electors'");
  MatchOptions o = MatchOptions::for_mode(m);
  o.search.partial = partial;
  if (!orientation) o.search.enabled[static_cast<int>(PruneTest::Orientation)] = false;
  if (!symmetry) o.prepare.use_symmetry = false;
  if (!diagnosis) o.prepare.use_diagnosis = false;
  if (max_tree_nodes <= 0) throw InvalidInputError("max_tree_nodes must be > 0");
  o.search.max_tree_nodes = max_tree_nodes;
  for (const auto& name : disable) {
    bool found = false;
    for (int t = 0; t < kPruneTestCount; ++t)
      if (name == prune_test_name(static_cast<PruneTest>(t))) {
        o.search.enabled[t] = false;
        found = true;
      }
    if (!found) throw InvalidInputError("unknown pruning test '" + name + "'");
  }
  return o;
}

// `x` as an int option value: integral and within int's range (the library checks the range
// that makes sense; this only keeps the conversion defined).
int as_int(const std::string& key, double x) {
  if (!(x >= -2147483648.0 && x <= 2147483647.0) || x != std::floor(x))
    throw InvalidInputError("option '" + key + "' must be an integer, got " + py::repr(py::float_(x)).cast<std::string>());
  return static_cast<int>(x);
}

// Named numeric options of a match (`tolerances=` of symcorr.match), for experiments and tuning.
void apply_tolerances(MatchOptions& o, const py::dict& tolerances) {
  for (const auto& [k, v] : tolerances) {
    const std::string key = py::str(k);
    const double x = v.cast<double>();
    if (!std::isfinite(x) || x < 0) throw InvalidInputError("tolerance '" + key + "' must be finite and >= 0");
    if (key == "centricity") o.search.centricity_tolerance = x;
    else if (key == "trunk_distance") o.search.trunk_tolerance = x;
    else if (key == "trunk_core_share") o.search.trunk_core_share_tolerance = x;
    else if (key == "trunk_same_core_count") o.search.trunk_same_core_count = x != 0;
    else if (key == "orientation_roots_when_undecided") o.search.orientation_roots_when_undecided = x != 0;
    else if (key == "path_length") o.search.path_length_tolerance = x;
    else if (key == "path_radius") o.search.path_radius_tolerance = x;
    else if (key == "part_consistency") o.search.part_consistency = x != 0;
    else if (key == "rotation_distortion") o.search.rotation_distortion_tolerance = x;
    else if (key == "orientation_confidence") o.search.orientation_confidence = x;
    else if (key == "spatial_references") o.search.spatial_references = as_int(key, x);
    else if (key == "spatial_both_directions") o.search.spatial_both_directions = x != 0;
    else if (key == "spatial_flat_volume") o.search.spatial_flat_volume = x;
    else if (key == "spatial_max_stress") o.search.spatial_max_stress = x;
    else if (key == "part_share") o.search.part_share_tolerance = x;
    else if (key == "null_slack") o.search.null_slack = as_int(key, x);
    else if (key == "max_candidates") o.search.max_candidates = as_int(key, x);
    else if (key == "min_length_ratio") o.voting.min_length_ratio = x;
    else if (key == "profile_scale") o.voting.profile_scale = x;
    else if (key == "icd_power") o.voting.icd_power = x;
    else if (key == "min_vote_share") o.sa.min_vote_share = x;
    else if (key == "sa_iterations") o.sa.max_iterations = as_int(key, x);
    else throw InvalidInputError("unknown tolerance '" + key + "'");
  }
}

// Named numeric options of the per-shape preparation (`options=` of symcorr.prepare).
void apply_prepare_options(PrepareOptions& o, const py::dict& options) {
  for (const auto& [k, v] : options) {
    const std::string key = py::str(k);
    const double x = v.cast<double>();
    if (!std::isfinite(x) || x < 0) throw InvalidInputError("prepare option '" + key + "' must be finite and >= 0");
    if (key == "canonical_samples") o.canonical_form.samples = as_int(key, x);
    else if (key == "canonical_min_volume_ratio") o.canonical_form.min_volume_ratio = x;
    else if (key == "canonical_candidate_axes") o.canonical_form.candidate_axes = as_int(key, x);
    else if (key == "canonical_checks") {  // 0: no check forms; else keep the default sample counts
      if (x == 0) o.canonical_form.check_samples.clear();
    }
    else if (key == "orientation_min_chirality") o.orientation_min_chirality = x;
    else if (key == "orientation_component_share") o.orientation_component_share = x;
    else if (key == "axes_avoid_paired_links") o.symmetry.axes_avoid_paired_links = x != 0;
    else if (key == "group_score_margin") o.symmetry.group_score_margin = x;
    else if (key == "axis_threshold") o.symmetry.axis_threshold = x;
    else if (key == "min_scoping_core_share") o.diagnosis.min_scoping_core_share = x;
    else if (key == "unity_length_tolerance") o.diagnosis.unity_length_tolerance = x;
    else if (key == "trunk_by_paired") o.trunk_by_paired = x != 0;
    else if (key == "trunk_min_pairs") o.trunk_min_pairs = as_int(key, x);
    else if (key == "ic_sigma_ratio") o.ic.sigma_ratio = x;
    else if (key == "profile_bins") o.profile.bins = as_int(key, x);
    else if (key == "profile_range") o.profile.range = x;
    else if (key == "max_input_vertices") o.skeleton.max_input_vertices = as_int(key, x);
    else throw InvalidInputError("unknown prepare option '" + key + "'");
  }
}

// Preparation options of symcorr.prepare's arguments (mode, switches, named options, progress).
PrepareOptions prepare_options_from(const std::string& mode, bool symmetry, bool diagnosis, const py::dict& options,
                                    const py::object& progress) {
  MatchOptions o = options_from(mode, true, true, symmetry, diagnosis, 1, {});
  apply_prepare_options(o.prepare, options);
  o.prepare.progress = progress_from(progress);  // also checks for Ctrl-C
  return o.prepare;
}

// (shape, read from the cache, note) of `prepare(cache, &hit, &note)`, without the GIL.
template <class Prepare>
py::tuple through_cache(const std::string& cache_dir, const Prepare& prepare) {
  bool hit = false;
  std::string note;
  std::shared_ptr<PreparedShape> shape;
  {
    py::gil_scoped_release release;
    const PreparedShapeCache cache(cache_dir);
    shape = std::make_shared<PreparedShape>(prepare(cache, &hit, &note));
  }
  return py::make_tuple(shape, hit, note);
}

// Entry (a, b, c) of a #F³ feature-triple table of `s` (0 when the table is absent).
double triple_entry(const PreparedShape& s, const std::vector<double>& table, int a, int b, int c) {
  const int F = s.n_features();
  if (a < 0 || b < 0 || c < 0 || a >= F || b >= F || c >= F) throw InvalidInputError("feature index out of range");
  if (table.size() != static_cast<size_t>(F) * F * F) return 0.0;
  return table[(static_cast<size_t>(a) * F + b) * F + c];
}

}  // namespace

void bind_match(py::module_& m) {
  py::class_<PreparedShape, std::shared_ptr<PreparedShape>>(m, "PreparedShape",
                                                            "Per-shape preprocessing reusable across many matches.")
      .def_readonly("name", &PreparedShape::name)
      .def_readonly("skeleton", &PreparedShape::skeleton)
      .def_property_readonly("n_features", &PreparedShape::n_features)
      .def_property_readonly("feature_nodes",
                             [](const PreparedShape& s) {
                               std::vector<int> v;
                               for (const auto& f : s.features) v.push_back(f.node);
                               return v;
                             })
      .def_property_readonly("surface_vertices",
                             [](const PreparedShape& s) {
                               std::vector<int> v;
                               for (const auto& f : s.features) v.push_back(f.surface_vertex);
                               return v;
                             })
      .def_property_readonly("symmetry_pairs",
                             [](const PreparedShape& s) {
                               std::vector<std::pair<int, int>> v;
                               for (int f = 0; f < s.n_features(); ++f)
                                 if (s.partner[f] > f) v.push_back({f, s.partner[f]});
                               return v;
                             })
      .def_property_readonly(
          "symmetry_link_pairs",
          [](const PreparedShape& s) {
            std::vector<std::tuple<int, int, int, double>> v;
            for (const auto& p : s.symmetry.link_pairs) {
              const auto far = [&](int l, int end) {
                const auto& L = s.symmetry.links[l];
                return end >= 0 ? end : (L.from == p.junction ? L.to : L.from);
              };
              v.emplace_back(p.junction, far(p.link_a, p.end_a), far(p.link_b, p.end_b), p.score);
            }
            return v;
          },
          "every symmetric link pair of the voting as (junction node, far end of link a, far end of link b, score), "
          "skeleton node ids")
      .def_property_readonly("weak_connecters", [](const PreparedShape& s) { return s.structure.weak_connecters; })
      .def_property_readonly("core_paths", [](const PreparedShape& s) { return s.structure.core_paths; },
                             "symmetry axes / core paths as skeleton node sequences")
      .def_property_readonly("core_nodes", [](const PreparedShape& s) { return s.structure.core_nodes; })
      .def_property_readonly("node_symmetry_score", [](const PreparedShape& s) { return s.symmetry.node_score; },
                             "#N junction-span votes per skeleton node")
      .def_property_readonly("symmetry_groups", [](const PreparedShape& s) { return s.symmetry.groups; })
      .def_property_readonly("sub_skeleton", [](const PreparedShape& s) { return s.structure.part; },
                             "#N sub-skeleton id per node after breaking weak connecters")
      .def_property_readonly("orientation_nodes",
                             [](const PreparedShape& s) {
                               std::vector<int> v;
                               for (int f = 0; f < static_cast<int>(s.orientation_node.size()); ++f)
                                 if (s.orientation_node[f]) v.push_back(f);
                               return v;
                             },
                             "features that take part in the orientation test's handedness triples")
      .def(
          "handedness",
          [](const PreparedShape& s, int a, int b, int c) { return triple_entry(s, s.handedness, a, b, c); },
          py::arg("a"), py::arg("b"), py::arg("c"),
          "handedness of the feature triple (a, b, c) used by the orientation test (0 when not an orientation triple)")
      .def(
          "root_handedness",
          [](const PreparedShape& s, int a, int b, int c) { return triple_entry(s, s.root_handedness, a, b, c); },
          py::arg("a"), py::arg("b"), py::arg("c"),
          "chirality of the limbs' roots of the end-feature triple (a, b, c), used by the orientation test when a "
          "canonical form is undecided (0 when not confident)")
      .def_property_readonly("canonical_form_decided", [](const PreparedShape& s) { return s.canonical_form_decided; },
                             "every oriented canonical form of the shape decided its reflection")
      .def_property_readonly("embedding_positions", [](const PreparedShape& s) { return s.embedding.positions; },
                             "#N x 3 least-squares MDS positions of the skeleton nodes (per sub-skeleton)")
      .def_property_readonly("embedding_stress", [](const PreparedShape& s) { return s.embedding.part_normalized_stress; },
                             "#parts normalized SMACOF stress of each sub-skeleton's embedding")
      .def_property_readonly("embedding_part", [](const PreparedShape& s) { return s.embedding.part; },
                             "#N MDS part (sub-skeleton) of each skeleton node")
      .def_readonly("centricity", &PreparedShape::centricity, "#F normalized centricity (eq. 3.1)")
      .def_readonly("trunk", &PreparedShape::trunk, "#F normalized trunk distance (eq. 3.2; NaN without a core)")
      .def_readonly("part_share", &PreparedShape::part_share, "#F sub-skeleton length share")
      .def_readonly("core_share", &PreparedShape::core_share, "core-path length / skeleton length")
      .def_readonly("path_length", &PreparedShape::path_length, "#F×#F normalized skeleton path lengths (eq. 3.3)")
      .def_readonly("path_radius", &PreparedShape::path_radius, "#F×#F normalized mean path radii (eq. 3.4)")
      .def_readonly("limb_bend", &PreparedShape::limb_bend,
                    "#F side of each paired end's limb from its distal bend (0: undecided or unpaired)")
      .def_property_readonly(
          "side_relation",
          [](const PreparedShape& s) {
            const int m = s.n_features();
            Eigen::MatrixXi r(m, m);
            for (int a = 0; a < m; ++a)
              for (int b = 0; b < m; ++b) r(a, b) = s.side(a, b);
            return r;
          },
          "#F×#F: +1 same side of the body, -1 opposite sides, 0 unknown (features/side_relation.h)")
      .def_readonly("distance_profile", &PreparedShape::distance_profile,
                    "#F×bins geodesic distance profile of each feature's surface vertex (features/distance_profile.h)")
      .def_property_readonly("messages", [](const PreparedShape& s) { return s.messages; })
      .def_property_readonly("timings_ms", [](const PreparedShape& s) {
        py::dict d;
        for (const auto& e : s.timings.entries) d[py::str(e.first)] = e.second;
        return d;
      });

  m.def(
      "_prepare",
      [](const py::object& V, const py::object& F, const std::string& mode, const Skeleton* skeleton,
         bool symmetry, bool diagnosis, const std::string& name, const py::object& progress,
         const py::dict& options) {
        const TriangleMesh mesh = mesh_from_arrays(V, F);
        MatchOptions o = options_from(mode, true, true, symmetry, diagnosis, 1, {});
        apply_prepare_options(o.prepare, options);
        o.prepare.progress = progress_from(progress);  // also checks for Ctrl-C
        py::gil_scoped_release release;
        return std::make_shared<PreparedShape>(prepare_shape(mesh, o.prepare, skeleton, name));
      },
      py::arg("vertices"), py::arg("faces"), py::arg("mode") = "thesis", py::arg("skeleton") = nullptr,
      py::arg("symmetry") = true, py::arg("diagnosis") = true, py::arg("name") = "",
      py::arg("progress") = py::none(), py::arg("options") = py::dict());

  m.def(
      "_prepare_cached",
      [](const py::object& V, const py::object& F, const std::string& cache_dir, const std::string& mode,
         const Skeleton* skeleton, bool symmetry, bool diagnosis, const std::string& name, const py::object& progress,
         const py::dict& options) {
        const TriangleMesh mesh = mesh_from_arrays(V, F);
        const PrepareOptions o = prepare_options_from(mode, symmetry, diagnosis, options, progress);
        return through_cache(cache_dir, [&](const PreparedShapeCache& cache, bool* hit, std::string* note) {
          return cache.prepare(mesh, o, skeleton, name, hit, note);
        });
      },
      py::arg("vertices"), py::arg("faces"), py::arg("cache_dir"), py::arg("mode") = "thesis",
      py::arg("skeleton") = nullptr, py::arg("symmetry") = true, py::arg("diagnosis") = true, py::arg("name") = "",
      py::arg("progress") = py::none(), py::arg("options") = py::dict());
  m.def(
      "_prepare_file_cached",
      [](const std::string& path, const std::string& cache_dir, const std::string& mode, const Skeleton* skeleton,
         bool symmetry, bool diagnosis, const std::string& name, const py::object& progress, const py::dict& options) {
        const PrepareOptions o = prepare_options_from(mode, symmetry, diagnosis, options, progress);
        return through_cache(cache_dir, [&](const PreparedShapeCache& cache, bool* hit, std::string* note) {
          return cache.prepare_file(path, o, skeleton, name, hit, note);
        });
      },
      py::arg("path"), py::arg("cache_dir"), py::arg("mode") = "thesis", py::arg("skeleton") = nullptr,
      py::arg("symmetry") = true, py::arg("diagnosis") = true, py::arg("name") = "",
      py::arg("progress") = py::none(), py::arg("options") = py::dict());
  m.def(
      "prepared_shape_key",
      [](const py::object& V, const py::object& F, const std::string& mode, const Skeleton* skeleton, bool symmetry,
         bool diagnosis, const py::dict& options) {
        const TriangleMesh mesh = mesh_from_arrays(V, F);
        MatchOptions o = options_from(mode, true, true, symmetry, diagnosis, 1, {});
        apply_prepare_options(o.prepare, options);
        return prepared_shape_key(mesh, o.prepare, skeleton);
      },
      py::arg("vertices"), py::arg("faces"), py::arg("mode") = "thesis", py::arg("skeleton") = nullptr,
      py::arg("symmetry") = true, py::arg("diagnosis") = true, py::arg("options") = py::dict(),
      "Cache key of a prepared shape (cache/prepared_shape_cache.h): '<mesh hash>-<preparation hash>'.");

  m.def(
      "icd",
      [](const PreparedShape& P, const PreparedShape& Q, const std::vector<std::pair<int, int>>& pairs) {
        for (const auto& [a, b] : pairs)
          if (a < 0 || a >= P.n_features() || b < 0 || b >= Q.n_features())
            throw InvalidInputError("feature id out of range in icd()");
        return icd_normalized(*P.ic, *Q.ic, pairs);
      },
      py::arg("source"), py::arg("target"), py::arg("pairs"),
      "Normalized intersection-configuration distance of a correspondence given as (source, target) feature pairs.");
  m.def(
      "oriented_canonical_form",
      [](const py::object& V, const py::object& F, int samples, double min_volume_ratio) {
        const TriangleMesh mesh = mesh_from_arrays(V, F);
        CanonicalFormOptions o;
        o.samples = samples;
        o.min_volume_ratio = min_volume_ratio;
        OrientedCanonicalForm c;
        {
          py::gil_scoped_release release;
          const HeatMethodSolver heat(mesh);
          c = oriented_canonical_form(mesh, heat, o);
        }
        py::dict d;
        d["positions"] = Eigen::MatrixXd(c.positions);
        d["centroid"] = Eigen::Vector3d(c.centroid.transpose());
        d["samples"] = c.samples;
        d["third_axis"] = c.third_axis;
        d["volume_ratio"] = c.volume_ratio;
        d["decided"] = c.decided;
        d["checks"] = static_cast<int>(c.checks.size());
        return d;
      },
      py::arg("vertices"), py::arg("faces"), py::arg("samples") = 32, py::arg("min_volume_ratio") = 0.5,
      "Oriented canonical form of a mesh (embedding/oriented_canonical_form.h): dict with positions (#V x 3), "
      "centroid, samples, third_axis, volume_ratio, decided, checks (number of check forms).");
  m.def(
      "_explain",
      [](const PreparedShape& P, const PreparedShape& Q, const std::vector<std::pair<int, int>>& pairs,
         const std::string& mode, bool orientation, const std::vector<std::string>& disable,
         const py::dict& tolerances) {
        MatchOptions o = options_from(mode, true, orientation, true, true, 1, disable);
        apply_tolerances(o, tolerances);
        o.search.mode = o.mode;
        std::vector<std::tuple<int, int, int, std::string>> out;
        for (const auto& v : explain_correspondence(P, Q, pairs, o.search))
          out.emplace_back(v.source, v.target, v.level,
                           v.failed_test < 0 ? std::string() : prune_test_name(static_cast<PruneTest>(v.failed_test)));
        return out;
      },
      py::arg("source"), py::arg("target"), py::arg("pairs"), py::arg("mode") = "thesis",
      py::arg("orientation") = true, py::arg("disable") = std::vector<std::string>{},
      py::arg("tolerances") = py::dict(),
      "Walk the search along a given correspondence: (source, target, level, first failing test or '') per pair, "
      "in search order (see explain_correspondence in correspondence_search.h).");
  m.def(
      "default_tolerances",
      []() {
        const MatchOptions o;
        py::dict d;
        d["centricity"] = o.search.centricity_tolerance;
        d["trunk_distance"] = o.search.trunk_tolerance;
        d["trunk_core_share"] = o.search.trunk_core_share_tolerance;
        d["path_length"] = o.search.path_length_tolerance;
        d["path_radius"] = o.search.path_radius_tolerance;
        d["rotation_distortion"] = o.search.rotation_distortion_tolerance;
        d["orientation_confidence"] = o.search.orientation_confidence;
        d["part_share"] = o.search.part_share_tolerance;
        d["spatial_flat_volume"] = o.search.spatial_flat_volume;
        d["spatial_max_stress"] = o.search.spatial_max_stress;
        d["min_length_ratio"] = o.voting.min_length_ratio;
        d["profile_scale"] = o.voting.profile_scale;
        d["icd_power"] = o.voting.icd_power;
        d["min_vote_share"] = o.sa.min_vote_share;
        return d;
      },
      "The engine's default value of the numeric tolerances that `match(tolerances=...)` accepts.");
  m.def(
      "_candidates",
      [](const PreparedShape& P, const PreparedShape& Q, const std::string& mode, bool orientation,
         const std::vector<std::string>& disable, const py::dict& tolerances) {
        MatchOptions o = options_from(mode, true, orientation, true, true, 300000, disable);
        apply_tolerances(o, tolerances);
        o.search.mode = o.mode;
        o.search.min_leaf_ratio = o.voting.min_length_ratio;  // as match_prepared
        SearchResult sr;
        {
          py::gil_scoped_release release;
          sr = correspondence_search(P, Q, o.search);
        }
        std::vector<std::pair<std::vector<std::pair<int, int>>, double>> out;
        for (auto& c : sr.candidates) out.emplace_back(std::move(c.matches), c.icd);
        return out;
      },
      py::arg("source"), py::arg("target"), py::arg("mode") = "thesis", py::arg("orientation") = true,
      py::arg("disable") = std::vector<std::string>{}, py::arg("tolerances") = py::dict(),
      "The search's candidate correspondences (leaves) as (pairs, normalized ICD), lowest ICD first.");
  m.def(
      "_match_prepared",
      [](const PreparedShape& P, const PreparedShape& Q, const std::string& mode, bool partial, bool orientation,
         long long max_tree_nodes, const std::vector<std::string>& disable, const py::dict& tolerances) {
        MatchOptions o = options_from(mode, partial, orientation, true, true, max_tree_nodes, disable);
        apply_tolerances(o, tolerances);
        o.progress = progress_from(py::none());  // Ctrl-C stops the search and the SA iteration
        std::string text;
        {
          py::gil_scoped_release release;
          const MatchResult r = match_prepared(P, Q, o);
          text = match_to_json(P, Q, r, P.name, Q.name, mode, -1);
        }
        return text;
      },
      py::arg("source"), py::arg("target"), py::arg("mode") = "thesis", py::arg("partial") = true,
      py::arg("orientation") = true, py::arg("max_tree_nodes") = 300000,
      py::arg("disable") = std::vector<std::string>{}, py::arg("tolerances") = py::dict());
}

}  // namespace symcorr::python
