#pragma once
// `isolayer inspect FILE|DIR`: what an artefact holds and where a run stands.
//  - FILE (any isolayer artefact): its datasets with dtype, shape, unit and description, its
//    provenance (stage, version, build, hashes, creation time, parameters), its other root
//    attributes, the key figures of its `report` fragment, whether it passes its schema and
//    checksums, and whether its XDMF sidecar names only datasets it has, with their shapes.
//  - DIR (a run directory, finished or not): each stage of the pipeline, done and up to date
//    or why it would run again (the runner's own rules), and the other files there.
// Generic over artefacts: nothing here knows one stage from another.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "runner.h"

namespace isolayer::run {

// Throws InputError when `file` is missing or not an isolayer artefact.
nlohmann::json inspect_artefact(const std::filesystem::path& file);

// The directory is options.out_dir; options.mesh (may be empty), pipeline and overrides are
// those of the run. Throws InputError when it is not a directory.
nlohmann::json inspect_run_dir(const RunOptions& options);

// The human forms.
std::string artefact_text(const nlohmann::json& artefact);
std::string run_dir_text(const nlohmann::json& dir);

// The subcommand on `target` (a file or a directory): prints text, or JSON when `json`, and
// returns the exit status.
int inspect_main(const std::filesystem::path& target, RunOptions options, bool json);

}  // namespace isolayer::run
