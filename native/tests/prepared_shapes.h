#pragma once
// Shared fixtures of the engine tests: procedural shapes prepared once per test binary.
#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"

namespace symcorr::test {

/// The procedural humanoid prepared with the thesis-mode defaults (built on first use).
inline const PreparedShape& prepared_humanoid() {
  static const PreparedShape p = prepare_shape(make_humanoid(), MatchOptions::for_mode(MatchMode::Thesis).prepare);
  return p;
}

}  // namespace symcorr::test
