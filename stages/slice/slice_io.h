#pragma once
// slice.h5 (schemas/slice.json): the final ordered layers with thickness, sub-layer passes,
// rectifications and HT ratios, curved and planar.
#include <filesystem>
#include <string>

#include "decomposition_result.h"
#include "h5file.h"
#include "slice_layers.h"

namespace isolayer::slice {

void write_slice(const std::filesystem::path& path, const Decomposition& curved, const Decomposition& planar,
                 double ht_threshold, const h5::Provenance& provenance);

// The final curved layer patches (slice_layers.h), in slice.h5's patch order.
// @throw InputError naming the file and the problem (schema, checksums, misshapen datasets)
SliceLayers read_slice_layers(const std::filesystem::path& path);

}  // namespace isolayer::slice
