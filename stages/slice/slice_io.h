#pragma once
// slice.h5 (schemas/slice.json): the final ordered layers with thickness, sub-layer passes,
// rectifications and HT ratios, curved and planar.
#include <filesystem>
#include <string>

#include "decomposition.h"
#include "h5file.h"

namespace isolayer::slice {

void write_slice(const std::filesystem::path& path, const Decomposition& curved, const Decomposition& planar,
                 double ht_threshold, const h5::Provenance& provenance);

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
SliceLayers read_slice_layers(const std::filesystem::path& path);

}  // namespace isolayer::slice
