#pragma once
// verify.h5 (schemas/verify.json): the verifier's figures per `;LAYER:` block, the places
// where beads are unsupported, outside the part or hit by the head, the largest regions no
// bead reaches, and the report fragment (`verify`).
#include <filesystem>
#include <nlohmann/json.hpp>

#include <string_view>

#include "h5file.h"
#include "verify.h"

namespace isolayer::verify {

// The report fragment: {"verify": {...}} (docs/DESIGN.md's report.json contract).
nlohmann::json report(const VerifyResult& result, bool accepted, const std::string& gcode_file);

// The viewer's script (kViewerVerifyScript, viewer.h) of `gcode_text`, the G*-code `result`
// judged: its collisions (verify.h5 collisions/*), the verdict and the failed checks.
std::string viewer_script(const VerifyResult& result, std::string_view gcode_text);

// Writes verify.h5 and, beside it, the viewer's script (a side file: the runner re-runs verify
// when it is missing or changed).
void write_verify(const std::filesystem::path& output, const VerifyResult& result, const nlohmann::json& report,
                  std::string_view gcode_text, const h5::Provenance& provenance);

}  // namespace isolayer::verify
