#pragma once
// Running the built executables from tests.
#include <filesystem>
#include <string>
#include <vector>

namespace isolayer::test {

struct Run {
  int status = -1;
  std::string out, err;
};

// Runs build/bin/<program> with `args`, capturing stdout and stderr. `env` holds NAME=VALUE
// assignments; `wrapper` a command the program runs under (e.g. {"setpriv", "--reuid=65534"}).
Run run_program(const std::string& program, const std::vector<std::string>& args,
                const std::vector<std::string>& env = {}, const std::vector<std::string>& wrapper = {});

// A fresh empty directory under the system temp dir, removed at process exit.
std::filesystem::path temp_dir(const std::string& name);

std::filesystem::path model(const std::string& file);  // tests/data/parts/<file>, which must exist
std::string read_text(const std::filesystem::path& path);
void write_text(const std::filesystem::path& path, const std::string& text);
// Every file below `dir`, as relative paths (for "no artefact left behind").
std::vector<std::string> files_in(const std::filesystem::path& dir);

}  // namespace isolayer::test
