#pragma once
// path.h5 (schemas/path.json): per layer patch and sub-layer pass the strokes (CSR), each
// point's position, nozzle axis, thickness and ΔE, and which segments are ring-to-ring links;
// a travel joins consecutive strokes.
#include <filesystem>
#include <string>

#include "h5file.h"
#include "toolpath.h"

namespace isolayer::path {

// `report` is the artefact's JSON report fragment (key figures for report.json).
void write_path(const std::filesystem::path& path, const Toolpath& toolpath, const std::string& report,
                const h5::Provenance& provenance);
Toolpath read_toolpath(const std::filesystem::path& path);

}  // namespace isolayer::path
