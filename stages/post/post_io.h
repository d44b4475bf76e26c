#pragma once
// The post stage's outputs: print.gcode, print.<kinematics>.gcode and print.html (the toolpath
// viewer) beside the artefact (each
// written to a temporary name and renamed), then post.h5 (schemas/post.json) with the passes'
// places in the G*-code, the report fragment and, in its `side_files` attribute, the names and
// XXH3 hashes of the files written, so that the runner can tell whether they are still fresh.
#include <filesystem>
#include <optional>
#include <string_view>
#include <string>

#include "file_names.h"
#include "h5file.h"
#include "printer_files.h"

namespace isolayer::post {

// The report's `collision` key (docs/DESIGN.md) gains the travels no clear route was found for:
// `unresolved` becomes the path's unresolved points plus these travels, `accepted` whether
// machine.accept_collisions keeps a plan that has any.
struct CollisionTotals {
  std::size_t path_unresolved = 0;  // path.h5's collision.unresolved
  bool accept = false;              // machine.accept_collisions
};

// Also records files.viewer_plan (root attributes layers_method and head_clearance, datasets
// viewer/clearance_line and viewer/clearance_angle), so that the page can be made again.
void write_post(const std::filesystem::path& output, const PrinterFiles& files, const std::string& kinematics,
                double filament_diameter_mm, const CollisionTotals& collision, const h5::Provenance& provenance);

// The viewer's plan post.h5 recorded for the print.gcode beside it, or nullopt where `gcode_text`
// is not that file's text (by side_files' hash: another plan's page would mark the wrong moves).
// @throw InputError naming the file where post.h5 is not a valid post artefact
std::optional<ViewerPlan> read_viewer_plan(const std::filesystem::path& post_h5, std::string_view gcode_text);

}  // namespace isolayer::post
