#pragma once
// Running a stage executable as a child process.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace isolayer::run {

struct ChildResult {
  int exit_status = 0;  // the child's exit code, or 128 + signal number
  std::string out;      // its standard output, when captured
};

// Runs `program` with `args`; standard error passes through, standard output is captured
// when `capture_stdout`. The child is killed if the runner dies (so a killed run leaves no
// stage running behind it).
ChildResult run_child(const std::filesystem::path& program, const std::vector<std::string>& args, bool capture_stdout);

// Runs `check` in a forked copy of this process and returns what it returned there. Reading
// a damaged artefact can crash the HDF5 library itself (HDF5 1.10 has such bugs, found by
// fuzz_artefact_reader); in a child that crash gives the text "crashed: signal N" instead
// of killing the runner, so the file is rebuilt.
std::optional<std::string> run_isolated(const std::function<std::optional<std::string>()>& check);

// The directory of the running executable (where the stage executables are).
std::filesystem::path executable_dir();

}  // namespace isolayer::run
