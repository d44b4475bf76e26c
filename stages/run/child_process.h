#pragma once
// Running a stage executable as a child process.
#include <filesystem>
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

// The directory of the running executable (where the stage executables are).
std::filesystem::path executable_dir();

}  // namespace isolayer::run
