// Property: any tiny mesh, however broken, goes through skeleton → prepare → match to a result or
// a symcorr::Error — never a crash, a hang or another exception type (issue 18).
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "symcorr/core/exceptions.h"
#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/primitives.h"
#include "symcorr/skeleton/extract_skeleton.h"

using namespace symcorr;

namespace {

// A random mesh of one of five kinds: a jittered icosphere, a triangle soup over few vertices, a
// soup with repeated faces, an icosphere with faces removed (holes), and a soup of degenerate
// faces only (which must be an error).
TriangleMesh random_mesh(std::mt19937& rng, int kind) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  if (kind == 0 || kind == 3) {
    TriangleMesh m = make_icosphere(1 + static_cast<int>(rng() % 2), 0.5);
    for (int v = 0; v < m.n_vertices(); ++v)
      for (int k = 0; k < 3; ++k) m.V(v, k) += 0.2 * u(rng);
    if (kind == 3) {
      const int keep = m.n_faces() - 1 - static_cast<int>(rng() % 6);
      m.F.conservativeResize(keep, 3);
      m.face_polygon.resize(static_cast<size_t>(keep));
    }
    return m;
  }
  const int nv = 4 + static_cast<int>(rng() % 12), nf = 1 + static_cast<int>(rng() % 24);
  TriangleMesh m;
  m.V.resize(nv, 3);
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k) m.V(v, k) = u(rng);
  m.F.resize(nf, 3);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) m.F(f, k) = static_cast<int>(rng() % nv);
    if (kind == 2 && f > 0 && rng() % 3 == 0) m.F.row(f) = m.F.row(f - 1);  // repeated faces
    if (kind == 4) m.F(f, 2) = m.F(f, 1);                                      // degenerate
  }
  m.face_polygon.resize(static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) m.face_polygon[static_cast<size_t>(f)] = f;
  return m;
}

}  // namespace

TEST(RandomMeshesPropertyTest, every_tiny_mesh_gives_a_result_or_a_symcorr_error) {
  std::mt19937 rng(20261221);
  const MatchOptions o;
  int results = 0, errors = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const TriangleMesh m = random_mesh(rng, trial % 5);
    try {
      const PreparedShape P = prepare_shape(m, o.prepare);
      const MatchResult r = match_prepared(P, P, o);
      EXPECT_TRUE(!r.matches.empty() || !r.reason.empty()) << "trial " << trial;
      ++results;
    } catch (const Error&) {
      ++errors;  // a clear error is an allowed outcome
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << ": not a symcorr::Error: " << e.what();
    }
  }
  // Both outcomes occur: jittered spheres give results, degenerate soups errors.
  EXPECT_GT(results, 0);
  EXPECT_GT(errors, 0);
}
