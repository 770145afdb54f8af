#pragma once
/// \file side_consistency.h
/// \brief Whether a correspondence keeps left and right, from the evidence that holds across
/// poses: the limbs' distal bends (features/limb_bend.h), carried to the other features by their
/// side relations (features/side_relation.h). Beyond the thesis.
/// \ingroup search
///
/// - **Bends decide.** A match of two limb ends whose bends are clear in both shapes (|c| ≥
///   `kLimbBendMinChirality`) must have bends of the same sign, else a left limb went to a right one.
///   Its side is then *decided*.
/// - **Relations carry.** Two matches p → q and p' → q' whose side relations are known in both
///   shapes must keep them (same side stays same side), every one of them. A relation counts when one of the two
///   matches is decided; the other is then decided too, and so on (the left hand by the left foot,
///   its fingers by the hand). Relations between matches that nothing decides are not used: they
///   would only carry the first guess to all the others.
///
/// The search uses `side_evidence` for each new pair (and asks the canonical forms only where it is
/// silent); the SA iteration keeps only correspondences that `sides_consistent` accepts, so that
/// merging paths cannot put a hand on the side opposite to the foot it was matched with.

#include <utility>
#include <vector>

#include "symcorr/prepared/prepared_shape.h"

namespace symcorr {

/// Evidence on the side of one match p → q.
struct SideEvidence {
  bool bends_decide = false;  ///< both bends clear: `bends_agree` says whether they agree
  bool bends_agree = true;
  int same = 0;               ///< relations to decided matches that p → q keeps
  int opposite = 0;           ///< relations to decided matches that p → q reverses
  /// The bends, if they decide, must agree, and no relation may be reversed. Not a majority: a
  /// match decided through a reversed relation would otherwise let the matches it decided in turn
  /// (a hand's fingers) outvote the evidence it reversed (the feet).
  bool consistent() const { return (!bends_decide || bends_agree) && opposite == 0; }
  /// Something decided the side of p → q.
  bool decided() const { return bends_decide || same + opposite > 0; }
};

/// \brief For each match of `matched`, whether its side is decided: by its bends, or by a relation
/// to a decided match (transitively).
std::vector<char> decided_sides(const PreparedShape& P, const PreparedShape& Q,
                                const std::vector<std::pair<int, int>>& matched);

/// \brief Evidence on p → q against `matched` (`decided` from `decided_sides` of the same list;
/// entries equal to (p, q) are skipped). With p → q decided by its bends, relations to every
/// match count.
SideEvidence side_evidence(const PreparedShape& P, const PreparedShape& Q, int p, int q,
                           const std::vector<std::pair<int, int>>& matched, const std::vector<char>& decided);

/// \brief Every match of `pairs` is consistent (`SideEvidence::consistent`) against the others.
bool sides_consistent(const PreparedShape& P, const PreparedShape& Q, const std::vector<std::pair<int, int>>& pairs);

}  // namespace symcorr
