#pragma once
/// \file incremental_icd.h
/// \brief Raw intersection-configuration distance of a path of matches that grows and shrinks
/// at its end, as the path of a depth-first search does.

#include <cstddef>
#include <utility>
#include <vector>

#include "symcorr/voting/intersection_configuration.h"

namespace symcorr {

/// \brief The raw ICD (`intersection_configuration_distance`) of a path of (source, target)
/// matches, kept up to date while the path changes at its end.
///
/// `push` adds a match and returns the terms that involve it — the value of `icd_increment`
/// for the path before it, bit for bit — and `truncate` forgets the matches after a position.
/// The list of position pairs (with their table rows) is kept with the path, so a push costs
/// only its ~n³/2 table look-ups, where `icd_increment` also rebuilds the pair list of the
/// whole prefix and checks every match again. Both tables must stay alive and unchanged.
///
///     IncrementalIcd icd(source_table, target_table);
///     icd.push({0, 3});          // 0 terms with one match and no degenerate terms
///     icd.push({2, 1});
///     icd.truncate(1);           // back to {(0, 3)}
///     double raw = icd.raw();
class IncrementalIcd {
 public:
  /// \throw InvalidInputError when the tables were built with different `sigma_ratio`, `p` or
  ///        `include_degenerate`.
  IncrementalIcd(const IntersectionConfiguration& source, const IntersectionConfiguration& target);

  /// \brief Append `match` to the path; returns ICD(path + match) − ICD(path) (≥ 0).
  /// \throw InvalidInputError when an index is out of range.
  double push(std::pair<int, int> match);
  /// \brief Keep the first `n` matches of the path (no effect when it is not longer).
  void truncate(std::size_t n);

  /// Number of matches on the path.
  std::size_t size() const { return path_.size(); }
  /// Raw ICD of the whole path (0 for fewer than one match).
  double raw() const { return raw_.back(); }
  /// Raw ICD of the first `n` matches (`n` ≤ `size()`).
  double raw(std::size_t n) const { return raw_[n]; }
  /// Table look-up pairs summed by all pushes so far (a measure of the work done).
  long long terms() const { return terms_; }

 private:
  const IntersectionConfiguration* source_;
  const IntersectionConfiguration* target_;
  bool degenerate_ = true;
  std::vector<std::pair<int, int>> path_;
  std::vector<double> raw_{0.0};          // raw_[k] = raw ICD of path_[0, k)
  std::vector<std::size_t> pairs_at_{0};  // pairs_at_[k] = pairs of path_[0, k) in the list
  // The pair list (positions a ≥ b, in the order a outer, b inner), one entry per pair.
  std::vector<int> ps_, pt_;              // source / target pair ids
  std::vector<long long> rs_, rt_;        // their packed-table row bases
  std::vector<double> f_;                 // multiplicity: 1 for a == b, 2 otherwise
  long long terms_ = 0;
};

}  // namespace symcorr
