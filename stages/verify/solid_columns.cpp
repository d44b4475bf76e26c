#include "solid_columns.h"

#include <algorithm>
#include <cmath>

namespace isolayer::verify {

SolidColumns::SolidColumns(const TriangleMesh& surface, const GridFrame& frame)
    : frame_(frame), columns_(std::size_t(frame.dims[0]) * std::size_t(frame.dims[1])) {
  // Irrational-looking offsets: no column of a part modelled on round numbers lies on an edge.
  const double ox = 1.2345678e-7 * frame.voxel, oy = 2.7182818e-7 * frame.voxel;
  const auto& V = surface.V;
  for (Eigen::Index f = 0; f < surface.F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(surface.F(f, 0)), b = V.row(surface.F(f, 1)), c = V.row(surface.F(f, 2));
    const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (area2 == 0) continue;  // vertical: no vertical line crosses it
    const int sign = area2 < 0 ? +1 : -1;  // facing down (clockwise seen from above): entering
    const double x0 = std::min({a.x(), b.x(), c.x()}), x1 = std::max({a.x(), b.x(), c.x()});
    const double y0 = std::min({a.y(), b.y(), c.y()}), y1 = std::max({a.y(), b.y(), c.y()});
    const int i0 = std::max(0, int(std::ceil((x0 - frame.origin.x() - ox) / frame.voxel)));
    const int i1 = std::min(frame.dims[0] - 1, int(std::floor((x1 - frame.origin.x() - ox) / frame.voxel)));
    const int j0 = std::max(0, int(std::ceil((y0 - frame.origin.y() - oy) / frame.voxel)));
    const int j1 = std::min(frame.dims[1] - 1, int(std::floor((y1 - frame.origin.y() - oy) / frame.voxel)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double x = frame.origin.x() + i * frame.voxel + ox, y = frame.origin.y() + j * frame.voxel + oy;
        // Barycentric coordinates of (x, y) in the projected triangle.
        const double wa = ((b.x() - x) * (c.y() - y) - (b.y() - y) * (c.x() - x)) / area2;
        const double wb = ((c.x() - x) * (a.y() - y) - (c.y() - y) * (a.x() - x)) / area2;
        const double wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        columns_[std::size_t(j) * frame.dims[0] + i].push_back({wa * a.z() + wb * b.z() + wc * c.z(), sign});
      }
  }
  for (auto& col : columns_)
    std::sort(col.begin(), col.end(), [](const Crossing& p, const Crossing& q) { return p.z < q.z || (p.z == q.z && p.sign < q.sign); });
}

bool SolidColumns::inside(int i, int j, double z) const {
  if (i < 0 || j < 0 || i >= frame_.dims[0] || j >= frame_.dims[1]) return false;
  int winding = 0;
  for (const Crossing& c : columns_[std::size_t(j) * frame_.dims[0] + i]) {
    if (c.z >= z) break;
    winding += c.sign;
  }
  return winding > 0;
}

std::vector<unsigned char> SolidColumns::interior() const {
  std::vector<unsigned char> out(frame_.size(), 0);
  for (int j = 0; j < frame_.dims[1]; ++j)
    for (int i = 0; i < frame_.dims[0]; ++i) {
      const auto& col = columns_[std::size_t(j) * frame_.dims[0] + i];
      std::size_t next = 0;
      int winding = 0;
      for (int k = 0; k < frame_.dims[2]; ++k) {
        const double z = frame_.origin.z() + k * frame_.voxel;
        while (next < col.size() && col[next].z < z) winding += col[next++].sign;
        if (winding > 0) out[frame_.index(i, j, k)] = 1;
      }
    }
  return out;
}

}  // namespace isolayer::verify
