#pragma once
// report.json (docs/DESIGN.md, "report.json"): every stage writes the figures it knows as a JSON
// fragment in its artefact's `report` attribute; the runner merges the fragments of all
// stages, adds the parameters in force and the timings. Adding a stage adds its keys
// without a change here.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace isolayer::run {

// Merges `fragment` into `report`, objects key by key, other values replaced.
void merge_report(nlohmann::json& report, const nlohmann::json& fragment);

// The fragment an artefact carries (empty when it has none).
nlohmann::json report_fragment(const std::filesystem::path& artefact);

// A few lines for people at the end of a run: layers, HT curved against planar, path length,
// filament and estimated time, each when the report has it.
std::vector<std::string> summary_lines(const nlohmann::json& report);

// Why the plan must not be run, when its verification failed and was not accepted, or the path
// has points where no supported axis keeps the head clear and machine.accept_collisions is off
// (the run then ends with exit status 3), naming the file in `dir`; nullopt otherwise.
std::optional<std::string> plan_rejection(const nlohmann::json& report, const std::filesystem::path& dir);

// Writes the report atomically (temporary file, then rename).
void write_report(const std::filesystem::path& path, const nlohmann::json& report);

}  // namespace isolayer::run
