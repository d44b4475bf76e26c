#pragma once
// A uniform grid of segments for the advancing front's local intersection queries.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "planar_predicates.h"

namespace isolayer::fill::planar {

// Segments bucketed in a uniform grid of square cells, so that a step's checks look only
// near the step instead of along the whole front.
class SegmentGrid {
 public:
  SegmentGrid() = default;
  SegmentGrid(const Vec2& lo, const Vec2& hi, double cell)
      : origin_(lo), cell_(cell),
        nx_(1 + static_cast<int>((hi.x() - lo.x()) / cell)),
        ny_(1 + static_cast<int>((hi.y() - lo.y()) / cell)),
        cells_(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_)) {}

  void insert(int id, const Vec2& p, const Vec2& q) {
    for_cells_of(p, q, [&](std::vector<int>& c) { c.push_back(id); });
  }
  void erase(int id, const Vec2& p, const Vec2& q) {
    for_cells_of(p, q, [&](std::vector<int>& c) {
      const auto it = std::find(c.begin(), c.end(), id);
      if (it != c.end()) {
        *it = c.back();
        c.pop_back();
      }
    });
  }

  // The segments in the cells that the box [lo, hi] overlaps, each once: a superset of those
  // that come near the box.
  std::vector<int> near(const Vec2& lo, const Vec2& hi) const {
    ++stamp_now_;
    std::vector<int> out;
    for (int j = iy(lo.y()); j <= iy(hi.y()); ++j)
      for (int i = ix(lo.x()); i <= ix(hi.x()); ++i)
        for (int id : cells_[cell_index(i, j)]) {
          if (stamp_.size() <= static_cast<std::size_t>(id)) stamp_.resize(2 * static_cast<std::size_t>(id) + 16, 0);
          if (stamp_[id] == stamp_now_) continue;
          stamp_[id] = stamp_now_;
          out.push_back(id);
        }
    return out;
  }

 private:
  int ix(double x) const { return std::clamp(static_cast<int>(std::floor((x - origin_.x()) / cell_)), 0, nx_ - 1); }
  int iy(double y) const { return std::clamp(static_cast<int>(std::floor((y - origin_.y()) / cell_)), 0, ny_ - 1); }
  std::size_t cell_index(int i, int j) const { return static_cast<std::size_t>(j) * nx_ + i; }

  // The cells the segment pq passes through (those of its bounding box that its line cuts;
  // a little margin keeps segments along cell sides in both neighbours).
  template <class F>
  void for_cells_of(const Vec2& p, const Vec2& q, F f) {
    const double pad = 1e-6 * cell_, len = (q - p).norm();
    for (int j = iy(std::min(p.y(), q.y()) - pad); j <= iy(std::max(p.y(), q.y()) + pad); ++j)
      for (int i = ix(std::min(p.x(), q.x()) - pad); i <= ix(std::max(p.x(), q.x()) + pad); ++i) {
        const Vec2 c0 = origin_ + cell_ * Vec2(i, j);
        int below = 0, above = 0;
        for (const Vec2& corner : {c0, Vec2(c0 + Vec2(cell_, 0)), Vec2(c0 + Vec2(0, cell_)), Vec2(c0 + Vec2(cell_, cell_))}) {
          const double d = len > 0 ? orient(p, q, corner) / len : 0.0;
          below += d < -pad;
          above += d > pad;
        }
        if (below < 4 && above < 4) f(cells_[cell_index(i, j)]);
      }
  }

  Vec2 origin_ = Vec2::Zero();
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;
  mutable std::vector<unsigned> stamp_;
  mutable unsigned stamp_now_ = 0;
};

}  // namespace isolayer::fill::planar
