#pragma once
// Closed curves through a contour's points and their arc-length resampling (Section 2.2,
// Fig. 8: uniform spacing γ along a cubic spline with the chordal error under ε0).
#include <Eigen/Core>
#include <vector>

#include "mesh.h"

namespace isolayer::fill {

// A closed centripetal Catmull-Rom spline (a C1 piecewise cubic through every point;
// the centripetal form never overshoots into cusps or self-loops between close points),
// parametrised by arc length.
class ClosedSpline {
 public:
  explicit ClosedSpline(const Points3& points);
  double length() const { return length_; }
  // The point at arc length s (taken modulo the length).
  Eigen::Vector3d at(double s) const;

 private:
  Eigen::Vector3d segment_point(std::size_t i, double u) const;  // u in [0, 1] on segment i
  Points3 p_;
  std::vector<double> knot_gap_;  // centripetal parameter intervals, one per segment
  // Arc-length table: samples (segment, u, cumulative length).
  std::vector<std::size_t> table_segment_;
  std::vector<double> table_u_, table_s_;
  double length_ = 0;
};

struct ResampledLoop {
  Points3 points;                // n points, spacing γ along the spline
  std::vector<double> arc;       // arc length of each point
  double spacing = 0;            // γ
  double chordal_error = 0;      // largest distance between the spline and a chord
};

// n = ceil(L / γ) points with γ no larger than `target_edge` and small enough that every
// chord stays within `max_chordal_error` of the spline; at least `min_points`.
ResampledLoop resample(const ClosedSpline& spline, double target_edge, double max_chordal_error, int min_points = 6);

}  // namespace isolayer::fill
