#pragma once
// verify.h5 (schemas/verify.json): the verifier's figures per `;LAYER:` block, the places
// where beads are unsupported, outside the part or hit by the head, the largest regions no
// bead reaches, and the report fragment (`verify`).
#include <filesystem>
#include <nlohmann/json.hpp>

#include "h5file.h"
#include "verify.h"

namespace isolayer::verify {

// The report fragment: {"verify": {...}} (docs/DESIGN.md's report.json contract).
nlohmann::json report(const VerifyResult& result, bool accepted, const std::string& gcode_file);

void write_verify(const std::filesystem::path& output, const VerifyResult& result, const nlohmann::json& report,
                  const h5::Provenance& provenance);

}  // namespace isolayer::verify
