// isolayer: the command users run.
//   isolayer run MESH -o DIR [-c PIPELINE.toml] [--set stage.key=value]... [--from STAGE]
//                [--only STAGE] [--force] [--plots]
//   isolayer inspect FILE|DIR [--mesh MESH] [-c PIPELINE.toml] [--set ...]... [--json]
//   isolayer verify DIR [-c PIPELINE.toml] [--set verify.key=value]...
//   isolayer plots DIR
//   isolayer view GCODE [-o HTML]
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <sstream>

#include "error.h"
#include "inspect.h"
#include "plots.h"
#include "post_io.h"
#include "runner.h"
#include "version.h"
#include "text_file.h"
#include "viewer.h"

namespace {

using namespace isolayer;

void add_pipeline_options(CLI::App* cmd, std::string& pipeline, std::vector<std::string>& overrides) {
  cmd->add_option("-c,--config", pipeline, "pipeline file (default: the built-in pipelines/default.toml)");
  cmd->add_option("--set", overrides, "override a parameter: section.key=value (repeatable)");
}

int plots(const std::filesystem::path& dir, bool quiet) {
  try {
    const int status = run::make_plots(dir, quiet);
    // Status 2: the script has said which input is missing, in one line.
    if (status != 0 && status != kExitBadInput) std::cerr << "isolayer: plots failed (exit status " << status << ")\n";
    return status == 0 ? kExitOk : status == kExitBadInput ? kExitBadInput : kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "isolayer: " << e.what() << "\n";
    return kExitInternal;
  }
}

int view(const std::filesystem::path& gcode, std::filesystem::path html) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(gcode, ec)) {
    std::cerr << "isolayer: " << gcode.string() << (std::filesystem::exists(gcode, ec) ? ": is not a regular file" : ": no such file") << "\n";
    return kExitBadInput;
  }
  if (html.empty()) html = std::filesystem::path(gcode).replace_extension(".html");
  try {
    const std::string text = read_text_file(gcode);
    // The run's own record of this G*-code (the layer method, the clearance marks), where post.h5
    // beside it made it: the page is then the one post wrote.
    ViewerPlan plan;
    const auto post_h5 = gcode.parent_path() / "post.h5";
    // The G*-code is what the page shows: a post.h5 that cannot say more is named, not fatal.
    const std::string without = ": the page has no layer method nor clearance marks\n";
    if (std::filesystem::is_regular_file(post_h5, ec)) {
      try {
        if (const auto recorded = post::read_viewer_plan(post_h5, text))
          plan = *recorded;
        else
          std::cerr << "isolayer: " << post_h5.string() << " is of another G*-code than " << gcode.string() << without;
      } catch (const InputError& e) {
        std::cerr << "isolayer: " << e.what() << without;
      }
    }
    write_viewer(text, html, plan);
  } catch (const std::exception& e) {
    std::cerr << "isolayer: " << e.what() << "\n";
    return kExitInternal;
  }
  std::cerr << "isolayer: " << html.string() << "\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isolayer: curved-layer process planning for multi-axis FDM printing", "isolayer"};
  app.set_version_flag("--version", kToolVersion);
  app.require_subcommand(1);
  run::RunOptions o;
  std::string mesh, out, pipeline, from, only, target, html;
  bool with_plots = false, json = false;
  CLI::App* run_cmd = app.add_subcommand("run", "run the pipeline on a mesh, resuming where outputs are up to date");
  run_cmd->add_option("mesh", mesh, "the part: STL, OBJ, PLY or OFF")->required();
  run_cmd->add_option("-o,--output", out, "output directory")->required();
  add_pipeline_options(run_cmd, pipeline, o.overrides);
  run_cmd->add_option("--from", from, "re-run this stage and every one after it");
  run_cmd->add_option("--only", only, "run this stage alone");
  run_cmd->add_flag("--force", o.force, "re-run every stage even if up to date");
  run_cmd->add_option("--threads", o.threads, "worker threads per stage (default: all cores)");
  run_cmd->add_flag("-q,--quiet", o.quiet, "no messages but errors");
  run_cmd->add_flag("--plots", with_plots, "also write the PNG plots into the output directory (as `isolayer plots`)");

  CLI::App* inspect_cmd = app.add_subcommand(
      "inspect", "what an artefact holds (datasets, provenance, key figures, sidecar), or where a run directory stands");
  inspect_cmd->add_option("target", target, "an artefact (DIR/<stage>.h5) or a run directory")->required();
  inspect_cmd->add_option("--mesh", mesh, "for a directory: the mesh it was run on, to check that it is unchanged too");
  add_pipeline_options(inspect_cmd, pipeline, o.overrides);
  inspect_cmd->add_flag("--json", json, "print JSON instead of text");

  CLI::App* verify_cmd = app.add_subcommand(
      "verify", "verify a finished run's print.gcode against its part (the verify stage alone); exit 3 when the plan fails");
  verify_cmd->add_option("dir", target, "a run directory")->required();
  add_pipeline_options(verify_cmd, pipeline, o.overrides);
  verify_cmd->add_option("--threads", o.threads, "worker threads (default: all cores)");
  verify_cmd->add_flag("-q,--quiet", o.quiet, "no messages but errors");

  CLI::App* plots_cmd = app.add_subcommand(
      "plots", "PNG plots of a run directory: HT histograms curved vs planar (Fig. 27), thickness per layer, layers, field");
  plots_cmd->add_option("dir", target, "a run directory")->required();

  CLI::App* view_cmd = app.add_subcommand(
      "view", "a self-contained HTML toolpath viewer of a G*-code file (with the layer method and the clearance marks of "
              "post.h5 beside it; the page shows the collisions of print.verify.js beside it)");
  view_cmd->add_option("gcode", target, "the G*-code (DIR/print.gcode)")->required();
  view_cmd->add_option("-o,--output", html, "the page to write (default: the G*-code's name with .html)");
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
  o.pipeline = pipeline;
  if (*inspect_cmd) return run::inspect_main(target, o, json);
  if (*plots_cmd) return plots(target, false);
  if (*verify_cmd) {
    o.out_dir = target;
    return run::verify_run(o);
  }
  if (*view_cmd) return view(target, html);
  o.out_dir = out;
  if (!from.empty()) o.from = from;
  if (!only.empty()) o.only = only;
  const int status = run::run_pipeline(o);
  // A plan that fails its verification is written whole: its plots are wanted all the more.
  if (with_plots && (status == kExitOk || status == kExitPlanRejected)) {
    const int drawn = plots(o.out_dir, o.quiet);
    return drawn != kExitOk ? drawn : status;
  }
  return status;
}
