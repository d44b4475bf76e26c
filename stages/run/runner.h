#pragma once
// `isolayer run`: the pipeline runner. Reads the pipeline file, checks every stage's
// parameters first, then runs each stage's executable in turn, skipping stages whose output
// exists, validates and was made from the same inputs, parameters and tool version
// (makefile-style resume). Stops at the first failure, which the stage itself reports.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace isolayer::run {

struct RunOptions {
  std::filesystem::path mesh;
  std::filesystem::path out_dir;
  std::filesystem::path pipeline;  // empty: the built-in default
  std::vector<std::string> overrides;
  std::optional<std::string> from;  // re-run this stage and all after it
  std::optional<std::string> only;  // run this stage alone (its inputs must exist)
  bool force = false;               // re-run every stage selected
  int threads = 0;
  bool quiet = false;
};

// Why an existing output cannot be reused, or nullopt when it is up to date.
std::optional<std::string> stale_reason(const std::filesystem::path& output, const std::string& stage,
                                        const std::string& params_hash, const std::string& build,
                                        const std::vector<std::filesystem::path>& inputs);

// Returns the exit status for the command line.
int run_pipeline(const RunOptions& options);

// The exit status of a command's `body`: its own, or 2 with its one line on stderr for an
// InputError (none for an empty message: the stage has said it), 1 with the system's reason for
// an IoError (a full disk), 1 with "internal error" for anything else (docs/DESIGN.md, "Command line").
// `on_bad_input` runs after an InputError's line (the runner removes a run folder it made).
int exit_status_of(const std::function<int()>& body, const std::function<void()>& on_bad_input = {});

// `isolayer verify DIR`: the verification stage alone on a finished run in options.out_dir
// (its post.h5 with print.gcode beside it, and field.h5), its figures merged into
// DIR/report.json. Returns the exit status: 0, 2 for bad input, 3 when the plan fails.
int verify_run(const RunOptions& options);

// Where each stage of the pipeline stands in options.out_dir, by the same rules as a run
// (for `isolayer inspect DIR`). With no options.mesh, a stage reading the mesh is judged on
// everything but the mesh itself (inputs_checked false).
struct StageStatus {
  std::string stage;
  std::vector<std::string> inputs;  // as the pipeline names them ("mesh", "field")
  std::filesystem::path output;
  std::optional<std::string> stale;  // why it would run again; nullopt when done and up to date
  bool inputs_checked = true;
};
std::vector<StageStatus> pipeline_status(const RunOptions& options);

}  // namespace isolayer::run
