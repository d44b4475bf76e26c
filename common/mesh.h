#pragma once
// The triangle mesh value type every stage passes around: vertex positions (n x 3, mm) and
// faces (m x 3, zero-based vertex indices, counter-clockwise seen from outside).
#include <Eigen/Core>

namespace isolayer {

using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Points3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;  // points or unit vectors, one a row

struct TriangleMesh {
  Vertices V;
  Faces F;
  Eigen::Index vertex_count() const { return V.rows(); }
  Eigen::Index face_count() const { return F.rows(); }
};

}  // namespace isolayer
