#pragma once
// What later stages read back from slice.h5 (read_slice_layers, slice_io.h): a value type with
// no algorithm behind it.
#include <string>
#include <vector>

#include "mesh.h"

namespace isolayer::slice {

// The final curved layer patches as the path stage (supporting points, boundary) and the post
// stage (meshes for its travel check) need them, in slice.h5's patch order.
struct SliceLayers {
  std::vector<TriangleMesh> meshes;
  std::vector<int> order;
  std::vector<double> delta;
  std::vector<Points3> support;            // per patch, per vertex: the supporting point q'
  std::vector<std::vector<bool>> on_boundary;
  std::string method;  // what made the layers: "surface" (the paper's) or "volume"
};

}  // namespace isolayer::slice
