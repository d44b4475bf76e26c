#pragma once
// contours.h5 (schemas/contours.json): levels, loops (CSR) with normals, patch grouping.
#include <filesystem>

#include "contours.h"
#include "h5file.h"

namespace isolayer::contours {

void write_contours(const std::filesystem::path& path, const std::vector<Level>& levels, const h5::Provenance& provenance);

// What later stages read back: per level its value and patches, per patch its loops'
// points and normals (the mesh components and crossed edges are not kept).
std::vector<Level> read_contours(const std::filesystem::path& path);

}  // namespace isolayer::contours
