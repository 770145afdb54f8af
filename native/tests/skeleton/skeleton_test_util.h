#pragma once
// Helpers for skeleton tests: counting node kinds.
#include "symcorr/skeleton/skeleton.h"

namespace symcorr::test {

inline int count_kind(const Skeleton& s, NodeKind k) {
  int c = 0;
  for (NodeKind x : s.kind) c += x == k;
  return c;
}

}  // namespace symcorr::test
