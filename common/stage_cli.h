#pragma once
// The thin `main` every stage executable shares:
//   isolayer-<stage> INPUT... -o OUTPUT [-c PIPELINE.toml] [--set section.key=value]...
//                    [--threads N] [--quiet] [--check-params]
// It parses the command line, resolves and checks the parameters, calls the stage's run
// function and maps errors to exit statuses (2 for bad input or parameters, with one line
// on stderr; 1 for internal failures). --check-params only checks the parameters and prints
// {"params_hash": ..., "params": {...}} on stdout, for the runner.
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "h5file.h"
#include "params.h"

namespace isolayer {

struct StageContext {
  std::string stage;
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path output;
  Params process;  // [process]
  Params params;   // [<stage>]
  std::map<std::string, Params> also;  // other stages' sections this stage reads
  // Provenance for the output: stage, inputs hash, parameter hash and text.
  h5::Provenance provenance() const;
};

struct StageProgram {
  std::string name;                      // "field"
  std::string summary;                   // one line for --help
  std::vector<std::string> input_names;  // {"MESH"}: the positional inputs, in order
  std::vector<ParamSpec> params;         // the [<stage>] section
  std::function<void(const StageContext&)> run;
  // Other stages' sections this stage also reads (name, specs); part of its parameter hash.
  std::vector<std::pair<std::string, std::vector<ParamSpec>>> also_reads = {};
};

// Checks that `output` can be a stage's output file: not a directory, in a folder that exists.
// (Whether the folder is writable is found as its lock is taken, with the system's reason.)
// @throw InputError naming the path and the problem
void check_output_file(const std::filesystem::path& output);

int stage_main(int argc, char** argv, const StageProgram& program);

// The hash of the running executable: outputs made by another build are stale.
std::string build_id();

}  // namespace isolayer
