// isolayer: the command users run.
//   isolayer run MESH -o DIR [-c PIPELINE.toml] [--set stage.key=value]... [--from STAGE]
//                [--only STAGE] [--force]
#include <CLI/CLI.hpp>
#include <iostream>

#include "error.h"
#include "runner.h"
#include "version.h"

int main(int argc, char** argv) {
  using namespace isolayer;
  CLI::App app{"isolayer: curved-layer process planning for multi-axis FDM printing", "isolayer"};
  app.set_version_flag("--version", kToolVersion);
  app.require_subcommand(1);
  run::RunOptions o;
  std::string mesh, out, pipeline, from, only;
  CLI::App* run_cmd = app.add_subcommand("run", "run the pipeline on a mesh, resuming where outputs are up to date");
  run_cmd->add_option("mesh", mesh, "the part: STL, OBJ, PLY or OFF")->required();
  run_cmd->add_option("-o,--output", out, "output directory")->required();
  run_cmd->add_option("-c,--config", pipeline, "pipeline file (default: the built-in pipelines/default.toml)");
  run_cmd->add_option("--set", o.overrides, "override a parameter: section.key=value (repeatable)");
  run_cmd->add_option("--from", from, "re-run this stage and every one after it");
  run_cmd->add_option("--only", only, "run this stage alone");
  run_cmd->add_flag("--force", o.force, "re-run every stage even if up to date");
  run_cmd->add_option("--threads", o.threads, "worker threads per stage (default: all cores)");
  run_cmd->add_flag("-q,--quiet", o.quiet, "no messages but errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "isolayer: " << e.what() << " (see isolayer --help)\n";
    return kExitBadInput;
  }
  o.mesh = mesh;
  o.out_dir = out;
  o.pipeline = pipeline;
  if (!from.empty()) o.from = from;
  if (!only.empty()) o.only = only;
  return run::run_pipeline(o);
}
