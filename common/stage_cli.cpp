#include "stage_cli.h"

#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "error.h"
#include "folder_lock.h"
#include "hash.h"
#include "log.h"
#include "machine.h"
#include "process_params.h"
#include "provenance.h"

namespace isolayer {

h5::Provenance StageContext::provenance() const {
  h5::Provenance p;
  p.stage = stage;
  p.inputs_hash = inputs_hash(inputs);
  std::vector<Params> other;
  for (const auto& [name, values] : also) other.push_back(values);
  p.params_hash = params_hash(process, params, other);
  p.params = params_text(process, params, other);
  p.build = build_id();
  return p;
}

std::string build_id() {
  static const std::string id = hex64(hash_file("/proc/self/exe"));
  return id;
}

namespace {

nlohmann::json params_json(const Params& p) {
  nlohmann::json j = nlohmann::json::object();
  // Not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
  for (const auto& entry : p.values()) std::visit([&](const auto& x) { j[entry.first] = x; }, entry.second);
  return j;
}

std::string section_help(const std::string& section, const std::vector<ParamSpec>& specs) {
  std::string s = "\n[" + section + "] (--set " + section + ".KEY=VALUE):\n";
  for (const auto& spec : specs)
    s += "  " + spec.key + " = " + spec.default_text() + "    " + spec.help + "; " + spec.range_text() + "\n";
  return s;
}

// Every section the stage reads, its own first: key = default, what it does, range and unit.
std::string params_help(const StageProgram& program) {
  std::string s = "\nParameters, in the pipeline file (-c) or given with --set; each shown with its default:\n" +
                  section_help(program.name, program.params) + section_help(kProcessSection, process_param_specs());
  for (const auto& [name, specs] : program.also_reads) s += section_help(name, specs);
  return s;
}

}  // namespace

void check_output_file(const std::filesystem::path& output) {
  std::error_code ec;
  if (std::filesystem::is_directory(output, ec))
    throw InputError(output.string() + ": is a directory (-o names the output file)");
  const auto dir = output.has_parent_path() ? output.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::exists(dir, ec)) throw InputError(dir.string() + ": no such folder (for the output " + output.string() + ")");
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(dir.string() + ": is not a folder (for the output " + output.string() + ")");
}

int stage_main(int argc, char** argv, const StageProgram& program) {
  set_log_prefix("isolayer-" + program.name);
  CLI::App app{program.summary, "isolayer-" + program.name};
  std::vector<std::string> inputs;
  std::string output, pipeline;
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false, check_only = false;
  std::string input_names;
  for (const auto& n : program.input_names) input_names += (input_names.empty() ? "" : " ") + n;
  app.add_option("inputs", inputs, input_names)->expected(static_cast<int>(program.input_names.size()));
  app.add_option("-o,--output", output, "output file");
  app.add_option("-c,--config", pipeline, "pipeline file (default: the built-in pipelines/default.toml)");
  app.add_option("--set", overrides, "override a parameter: section.key=value (repeatable)");
  app.add_option("--threads", threads, "worker threads (default: all cores); results do not depend on it");
  app.add_flag("-q,--quiet", quiet, "no messages on stderr but errors");
  app.add_flag("--check-params", check_only, "check the parameters, print them as JSON and exit");
  app.footer(params_help(program));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "isolayer-" << program.name << ": " << e.what() << " (see --help)\n";
    return kExitBadInput;
  }
  set_log_quiet(quiet);
  try {
    const PipelineConfig config = load_pipeline(pipeline, overrides);
    StageContext ctx;
    ctx.stage = program.name;
    ctx.process = resolve_process_params(config);
    ctx.params = resolve_params(config, program.name, program.params);
    for (const auto& [name, specs] : program.also_reads)  // [machine] is checked whole (its presets, its solids)
      ctx.also[name] = name == machine::kMachineSection ? machine::resolve_machine_params(config)
                                                        : resolve_params(config, name, specs);
    if (check_only) {
      nlohmann::json j;
      j["params_hash"] = ctx.provenance().params_hash;
      j["build"] = build_id();
      j["params"] = params_json(ctx.params);
      j["process"] = params_json(ctx.process);
      std::cout << j.dump() << "\n";
      return kExitOk;
    }
    if (inputs.size() != program.input_names.size() || output.empty())
      throw InputError("usage: isolayer-" + program.name + " " + input_names + " -o OUTPUT (see --help)");
    for (const auto& i : inputs) ctx.inputs.emplace_back(i);
    ctx.output = output;
    check_output_file(ctx.output);
    // Held until the output is written: no other run writes into this folder meanwhile
    // (a stage run by `isolayer run` works under the runner's lock).
    const FolderLock lock(ctx.output.has_parent_path() ? ctx.output.parent_path() : std::filesystem::path("."));
    if (!lock.took_over().empty()) log_line(lock.took_over());
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<std::size_t>(threads));
    program.run(ctx);
    return kExitOk;
  } catch (const InputError& e) {
    std::cerr << "isolayer-" << program.name << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const PlanRejected& e) {
    std::cerr << "isolayer-" << program.name << ": " << e.what() << "\n";
    return kExitPlanRejected;
  } catch (const IoError& e) {
    std::cerr << "isolayer-" << program.name << ": " << e.what() << "\n";
    // Out at once: HDF5 1.10 crashes at exit (H5F__close_cb in its atexit handler) on a file whose
    // close failed for want of space, and the message is said; the temporary file is gone already
    // (the Writer's destructor ran as the error left it).
    std::fflush(nullptr);
    std::_Exit(kExitInternal);
  } catch (const std::exception& e) {
    std::cerr << "isolayer-" << program.name << ": internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace isolayer
