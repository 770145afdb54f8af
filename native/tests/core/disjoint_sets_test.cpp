#include "symcorr/core/disjoint_sets.h"

#include <gtest/gtest.h>

using namespace symcorr;

TEST(DisjointSetsTest, unite_merges_sets_and_reports_a_cycle) {
  DisjointSets s(6);
  EXPECT_TRUE(s.unite(0, 1));
  EXPECT_TRUE(s.unite(2, 3));
  EXPECT_TRUE(s.unite(1, 3));
  EXPECT_FALSE(s.unite(0, 2));  // already one set: the edge would close a cycle
  EXPECT_TRUE(s.same(0, 3));
  EXPECT_FALSE(s.same(0, 4));
  EXPECT_EQ(s.find(5), 5);
  // a's root hangs under b's root: the representative of the merged set is b's.
  DisjointSets t(3);
  t.unite(0, 1);
  EXPECT_EQ(t.find(0), 1);
  DisjointSets empty(0);  // no element: nothing to do, no crash
}
