#pragma once
// The self-contained HTML toolpath viewer (tools/viewer): three.js and the viewer's script
// bundled at build time into one page, with the G*-code text put into it, so the page opens
// in any browser with no network. Strokes coloured by layer or thickness (Eq. 12 solved for τ
// from the header's filament diameter and step-over), nozzle axes, a layer slider, orbit/zoom.
#include <filesystem>
#include <string>
#include <string_view>

namespace isolayer {

// The bundled page with its G*-code placeholder (compiled in by tools/viewer/bundle.cmake).
std::string_view viewer_template();

// The page showing `gcode_text`.
std::string viewer_html(std::string_view gcode_text);

// Writes viewer_html(gcode_text) to `html` atomically.
void write_viewer(const std::string& gcode_text, const std::filesystem::path& html);

}  // namespace isolayer
