#pragma once
/// \file disjoint_sets.h
/// \brief Union-find over the integers 0..n-1 (connected parts, cycle checks).
/// \ingroup core

#include <cstddef>
#include <numeric>
#include <vector>

namespace symcorr {

/// Disjoint sets with path halving. `unite(a, b)` hangs a's root under b's root, so the
/// representatives (and anything derived from their order) are deterministic.
class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(static_cast<std::size_t>(n > 0 ? n : 0)) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  /// Representative of x's set.
  int find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  /// Merge the sets of a and b; false when they were already one set.
  bool unite(int a, int b) {
    const int ra = find(a), rb = find(b);
    if (ra == rb) return false;
    parent_[ra] = rb;
    return true;
  }
  /// Whether a and b lie in one set.
  bool same(int a, int b) { return find(a) == find(b); }

 private:
  std::vector<int> parent_;
};

}  // namespace symcorr
