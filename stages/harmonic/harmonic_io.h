#pragma once
// layers.h5 (schemas/layers.json): per layer patch its 3D mesh, level and PCA direction.
#include <filesystem>
#include <vector>

#include "h5file.h"
#include "mesh.h"

namespace isolayer::harmonic {

struct Layer {
  int level = 0;
  double delta = 0;
  Eigen::Vector3d pca_normal = Eigen::Vector3d::UnitZ();  // d_p of the patch, towards growth
  TriangleMesh mesh;
  bool clipped = false;          // the harmonic surface left the part and was clipped to it
  std::size_t outside_before = 0;  // its vertices outside the part before clipping
};

void write_layers(const std::filesystem::path& path, const std::vector<Layer>& layers, const h5::Provenance& provenance);
std::vector<Layer> read_layers(const std::filesystem::path& path);

}  // namespace isolayer::harmonic
