#pragma once
// slice.h5 (schemas/slice.json): the final ordered layers with thickness, sub-layer passes,
// rectifications and HT ratios, curved and planar.
#include <filesystem>

#include "decomposition.h"
#include "h5file.h"

namespace isolayer::slice {

void write_slice(const std::filesystem::path& path, const Decomposition& curved, const Decomposition& planar,
                 double ht_threshold, const h5::Provenance& provenance);

}  // namespace isolayer::slice
