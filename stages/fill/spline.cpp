#include "spline.h"

#include <algorithm>
#include <cmath>

namespace isolayer::fill {

namespace {
constexpr int kTableSamples = 16;  // arc-length samples per segment
}

ClosedSpline::ClosedSpline(const Points3& points) : p_(points) {
  const std::size_t n = static_cast<std::size_t>(p_.rows());
  knot_gap_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    knot_gap_[i] = std::max(1e-12, std::sqrt((p_.row(static_cast<Eigen::Index>((i + 1) % n)) - p_.row(static_cast<Eigen::Index>(i))).norm()));
  table_segment_.push_back(0);
  table_u_.push_back(0);
  table_s_.push_back(0);
  Eigen::Vector3d prev = segment_point(0, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 1; k <= kTableSamples; ++k) {
      const double u = static_cast<double>(k) / kTableSamples;
      const Eigen::Vector3d q = segment_point(i, u);
      length_ += (q - prev).norm();
      prev = q;
      table_segment_.push_back(i);
      table_u_.push_back(u);
      table_s_.push_back(length_);
    }
}

// Centripetal Catmull-Rom on segment i (from point i to i+1), in the Barry-Goldman form.
Eigen::Vector3d ClosedSpline::segment_point(std::size_t i, double u) const {
  const std::size_t n = static_cast<std::size_t>(p_.rows());
  const auto P = [&](std::size_t k) -> Eigen::Vector3d { return p_.row(static_cast<Eigen::Index>(k % n)).transpose(); };
  const Eigen::Vector3d p0 = P(i + n - 1), p1 = P(i), p2 = P(i + 1), p3 = P(i + 2);
  const double t0 = 0, t1 = knot_gap_[(i + n - 1) % n], t2 = t1 + knot_gap_[i], t3 = t2 + knot_gap_[(i + 1) % n];
  const double t = t1 + u * (t2 - t1);
  const Eigen::Vector3d a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0);
  const Eigen::Vector3d a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1);
  const Eigen::Vector3d a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2);
  const Eigen::Vector3d b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0);
  const Eigen::Vector3d b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
  return ((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1);
}

Eigen::Vector3d ClosedSpline::at(double s) const {
  s = std::fmod(s, length_);
  if (s < 0) s += length_;
  const auto it = std::upper_bound(table_s_.begin(), table_s_.end(), s);
  const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(it - table_s_.begin()), 1, table_s_.size() - 1);
  const double ds = table_s_[k] - table_s_[k - 1];
  const double f = ds > 0 ? (s - table_s_[k - 1]) / ds : 0;
  const std::size_t seg = table_segment_[k];
  const double u0 = table_segment_[k - 1] == seg ? table_u_[k - 1] : 0.0;
  return segment_point(seg, u0 + f * (table_u_[k] - u0));
}

ResampledLoop resample(const ClosedSpline& spline, double target_edge, double eps0, int min_points) {
  const double L = spline.length();
  int n = std::max(min_points, static_cast<int>(std::ceil(L / target_edge)));
  ResampledLoop r;
  for (int attempt = 0; attempt < 30; ++attempt) {
    r.points.resize(n, 3);
    r.arc.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      r.arc[static_cast<std::size_t>(i)] = L * i / n;
      r.points.row(i) = spline.at(r.arc[static_cast<std::size_t>(i)]).transpose();
    }
    // Chordal error: the spline's distance from each chord, sampled inside the arc.
    r.chordal_error = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d a = r.points.row(i), b = r.points.row((i + 1) % n);
      for (double f : {0.25, 0.5, 0.75}) {
        const Eigen::Vector3d q = spline.at(L * (i + f) / n);
        const Eigen::Vector3d d = b - a;
        const double t = d.squaredNorm() > 0 ? std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
        r.chordal_error = std::max(r.chordal_error, (q - (a + t * d)).norm());
      }
    }
    r.spacing = L / n;
    if (r.chordal_error <= eps0) break;
    // The sagitta grows with the square of the spacing.
    n = static_cast<int>(std::ceil(n * std::max(1.2, std::sqrt(r.chordal_error / eps0))));
  }
  return r;
}

}  // namespace isolayer::fill
