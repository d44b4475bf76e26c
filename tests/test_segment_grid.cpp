// The advancing front's grid of segments (stages/fill/segment_grid.h): near() answers every
// segment that meets the query box (against brute force), each once, and only those in the
// cells their line crosses; segments on a cell side are in both cells; erase removes one.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "segment_grid.h"

using namespace isolayer::fill::planar;

namespace {

std::set<int> near_set(const SegmentGrid& grid, const Vec2& lo, const Vec2& hi) {
  const std::vector<int> ids = grid.near(lo, hi);
  const std::set<int> out(ids.begin(), ids.end());
  EXPECT_EQ(out.size(), ids.size()) << "an id answered twice";
  return out;
}

// Whether segment pq meets the closed box [lo, hi] (Liang-Barsky: p + t (q - p), t in [0, 1],
// clipped by each side's constraint den t <= num).
bool meets_box(const Vec2& p, const Vec2& q, const Vec2& lo, const Vec2& hi) {
  double t0 = 0, t1 = 1;
  const Vec2 d = q - p;
  for (int k = 0; k < 2; ++k)
    for (const auto& [den, num] : {std::pair{-d[k], p[k] - lo[k]}, std::pair{d[k], hi[k] - p[k]}}) {
      if (den == 0) {
        if (num < 0) return false;
      } else if (den < 0) {
        t0 = std::max(t0, num / den);
      } else {
        t1 = std::min(t1, num / den);
      }
    }
  return t0 <= t1;
}

}  // namespace

TEST(SegmentGrid, FindsASegmentOnlyInTheCellsItsLineCrosses) {
  SegmentGrid grid(Vec2(0, 0), Vec2(10, 10), 1);
  grid.insert(7, Vec2(0.5, 0.5), Vec2(3.5, 3.5));  // the diagonal of cells (0, 0) .. (3, 3)
  EXPECT_EQ(near_set(grid, Vec2(2.2, 2.1), Vec2(2.3, 2.2)), std::set<int>{7});
  // Cell (3, 0) lies in the segment's bounding box, but its line does not cross it.
  EXPECT_TRUE(near_set(grid, Vec2(3.2, 0.2), Vec2(3.8, 0.8)).empty());
  EXPECT_TRUE(near_set(grid, Vec2(6, 6), Vec2(7, 7)).empty());
  // A box over several of its cells answers it once.
  EXPECT_EQ(near_set(grid, Vec2(0, 0), Vec2(10, 10)), std::set<int>{7});
  EXPECT_EQ(near_set(grid, Vec2(0, 0), Vec2(10, 10)), std::set<int>{7}) << "and again on the next query";
}

TEST(SegmentGrid, ASegmentOnACellSideIsInBothCells) {
  SegmentGrid grid(Vec2(0, 0), Vec2(10, 10), 1);
  grid.insert(1, Vec2(0.5, 2), Vec2(3.5, 2));  // along y = 2: cells of rows 1 and 2
  EXPECT_EQ(near_set(grid, Vec2(1.2, 1.2), Vec2(1.8, 1.8)), std::set<int>{1});
  EXPECT_EQ(near_set(grid, Vec2(1.2, 2.2), Vec2(1.8, 2.8)), std::set<int>{1});
  EXPECT_TRUE(near_set(grid, Vec2(1.2, 3.2), Vec2(1.8, 3.8)).empty());
}

TEST(SegmentGrid, EraseRemovesOnlyThatSegment) {
  SegmentGrid grid(Vec2(0, 0), Vec2(10, 10), 1);
  grid.insert(1, Vec2(1, 1), Vec2(4, 1.5));
  grid.insert(2, Vec2(1, 1.2), Vec2(4, 1.2));
  grid.erase(1, Vec2(1, 1), Vec2(4, 1.5));
  EXPECT_EQ(near_set(grid, Vec2(0, 0), Vec2(5, 5)), std::set<int>{2});
  grid.erase(1, Vec2(1, 1), Vec2(4, 1.5));  // again: nothing left to remove
  EXPECT_EQ(near_set(grid, Vec2(0, 0), Vec2(5, 5)), std::set<int>{2});
}

// Points beyond the grid fall in its border cells: nothing is lost there.
TEST(SegmentGrid, OutsideTheGridTheBorderCellsAnswer) {
  SegmentGrid grid(Vec2(0, 0), Vec2(4, 4), 1);
  grid.insert(3, Vec2(4.5, 1.5), Vec2(9, 1.5));
  EXPECT_EQ(near_set(grid, Vec2(6, 1), Vec2(7, 2)), std::set<int>{3});
  EXPECT_EQ(near_set(grid, Vec2(50, 1.4), Vec2(51, 1.6)), std::set<int>{3});
  EXPECT_TRUE(near_set(grid, Vec2(3.1, 1.2), Vec2(3.9, 1.8)).empty());
}

// 300 random segments, 300 random boxes, all within the grid's extent (as the front's are):
// near() holds every segment that meets the box.
TEST(SegmentGrid, NearIsASupersetOfTheSegmentsMeetingTheBox) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 20), len(-3, 3), size(0, 2);
  SegmentGrid grid(Vec2(0, 0), Vec2(20, 20), 0.7);
  std::vector<std::pair<Vec2, Vec2>> segments;
  for (int i = 0; i < 300; ++i) {
    const Vec2 p(u(rng), u(rng));
    segments.emplace_back(p, (p + Vec2(len(rng), len(rng))).cwiseMax(0).cwiseMin(20));
    grid.insert(i, segments.back().first, segments.back().second);
  }
  int met = 0;
  for (int b = 0; b < 300; ++b) {
    const Vec2 lo(u(rng), u(rng)), hi = (lo + Vec2(size(rng), size(rng))).cwiseMin(20);
    const std::set<int> found = near_set(grid, lo, hi);
    for (int i = 0; i < 300; ++i)
      if (meets_box(segments[i].first, segments[i].second, lo, hi)) {
        ++met;
        EXPECT_TRUE(found.count(i)) << "segment " << i << " meets box " << b;
      }
  }
  EXPECT_GT(met, 100) << "the boxes meet segments often enough to test something";
}
