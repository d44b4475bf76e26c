#pragma once
// fill.h5 (schemas/fill.json): per layer patch its PCA frame, flattening and planar mesh.
#include <filesystem>
#include <vector>

#include "fill.h"
#include "h5file.h"

namespace isolayer::fill {

struct FilledLevelPatch {
  int level = 0;       // index into the contours' levels
  double delta = 0;    // the level's δ
  FilledPatch patch;
};

void write_fill(const std::filesystem::path& path, const std::vector<FilledLevelPatch>& patches, const h5::Provenance& provenance);
std::vector<FilledLevelPatch> read_fill(const std::filesystem::path& path);

}  // namespace isolayer::fill
