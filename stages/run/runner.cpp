#include "runner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "child_process.h"
#include "error.h"
#include "folder_lock.h"
#include "h5file.h"
#include "hash.h"
#include "log.h"
#include "params.h"
#include "machine.h"
#include "process_params.h"
#include "provenance.h"
#include "report.h"
#include "version.h"

namespace isolayer::run {
namespace {

struct PlannedStage {
  StageEntry entry;
  std::filesystem::path executable;
  std::filesystem::path output;
  std::vector<std::filesystem::path> inputs;
  std::string params_hash;
  std::string build;       // hash of the stage's executable
  nlohmann::json params;   // this stage's section, resolved
  nlohmann::json process;  // [process], resolved
};

std::vector<std::string> common_args(const RunOptions& o) {
  std::vector<std::string> a;
  if (!o.pipeline.empty()) a.insert(a.end(), {"-c", o.pipeline.string()});
  for (const auto& s : o.overrides) a.insert(a.end(), {"--set", s});
  return a;
}

// Every section of the pipeline file must belong to a stage or be [process] or [machine].
void check_sections(const PipelineConfig& config) {
  std::set<std::string> known = {kProcessSection, machine::kMachineSection};
  for (const auto& s : config.stages) known.insert(s.name);
  for (const auto& [section, _] : config.sections)
    if (!known.count(section))
      throw InputError(config.source + ": unknown section [" + section + "] (not a stage of pipeline.stages, nor [process] or [machine])");
}

// -o names the run folder: a file there, or a folder that cannot be made, is bad input (before
// any stage runs; whether it is writable is found as its lock is taken).
void check_run_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw InputError(dir.string() + ": is a file, not a folder (-o names the run folder)");
  for (auto p = dir.parent_path(); !p.empty(); p = p.parent_path()) {
    if (std::filesystem::is_directory(p, ec)) break;
    if (std::filesystem::exists(p, ec))
      throw InputError(dir.string() + ": cannot be made, " + p.string() + " is a file, not a folder");
    if (p == p.parent_path()) break;
  }
}

// Takes the run folder's lock and lets the stages work under it; says so when it took over a
// lock left by a run that was killed.
std::unique_ptr<FolderLock> lock_run_folder(const std::filesystem::path& dir) {
  auto lock = std::make_unique<FolderLock>(dir);
  if (!lock->took_over().empty()) log_line(lock->took_over());
  lock->share_with_children();
  return lock;
}

// Asks each stage to check its parameters before anything runs.
std::vector<PlannedStage> plan(const RunOptions& o, const PipelineConfig& config) {
  std::vector<PlannedStage> planned;
  const auto bin = executable_dir();
  for (const auto& entry : config.stages) {
    PlannedStage p;
    p.entry = entry;
    p.executable = bin / ("isolayer-" + entry.name);
    if (!std::filesystem::exists(p.executable))
      throw InputError(config.source + ": stage '" + entry.name + "' has no executable " + p.executable.string());
    p.output = o.out_dir / (entry.name + ".h5");
    for (const auto& in : entry.inputs) p.inputs.push_back(in == "mesh" ? o.mesh : o.out_dir / (in + ".h5"));
    std::vector<std::string> args = common_args(o);
    args.push_back("--check-params");
    const ChildResult r = run_child(p.executable, args, true);
    if (r.exit_status == kExitBadInput) throw InputError("");  // the stage has printed the reason
    if (r.exit_status != 0)
      throw std::runtime_error("isolayer-" + entry.name + " --check-params failed with status " +
                               std::to_string(r.exit_status));
    const auto j = nlohmann::json::parse(r.out);
    p.params_hash = j.at("params_hash").get<std::string>();
    p.build = j.at("build").get<std::string>();
    p.params = j.at("params");
    p.process = j.at("process");
    planned.push_back(std::move(p));
  }
  return planned;
}

// Removes the temporary files a killed stage may have left.
void remove_stale_temporaries(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp-") != std::string::npos || name.ends_with(".tmp")) std::filesystem::remove(e.path(), ec);
  }
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

// Files a stage wrote beside its artefact (h5::kAttrSideFiles) must still be there, unchanged.
std::optional<std::string> side_files_reason(const h5::Reader& r, const std::filesystem::path& output) {
  const auto text = r.string_attribute("", h5::kAttrSideFiles);
  if (!text) return std::nullopt;
  const auto files = nlohmann::json::parse(*text, nullptr, false);
  if (!files.is_object()) return std::string("its side_files attribute is not a JSON object");
  for (const auto& [name, hash] : files.items()) {
    const auto file = output.parent_path() / name;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) return "side file " + name + " is missing";
    if (!hash.is_string() || hex64(hash_file(file)) != hash.get<std::string>()) return "side file " + name + " changed";
  }
  return std::nullopt;
}

// stale_reason's checks, in this process.
std::optional<std::string> stale_reason_here(const std::filesystem::path& output, const std::string& stage,
                                             const std::string& params_hash, const std::string& build,
                                             const std::vector<std::filesystem::path>& inputs) {
  try {
    const h5::Reader r(output);
    // A stage's file is named after the stage; the artefact it holds names its schema
    // (the harmonic stage writes layers).
    const auto artefact = r.string_attribute("", h5::kAttrArtefact);
    if (!artefact) return "not an isolayer artefact";
    try {
      r.validate(*artefact);
    } catch (const std::out_of_range&) {
      return "holds an unknown artefact '" + *artefact + "'";
    }
    const h5::Provenance p = r.provenance();
    if (p.stage != stage) return "made by stage " + p.stage;
    if (r.string_attribute("", h5::kAttrToolVersion).value_or("") != kToolVersion) return "made by another version";
    if (p.build != build) return "made by another build";
    if (p.params_hash != params_hash) return "parameters changed";
    if (auto why = side_files_reason(r, output)) return why;
    if (p.inputs_hash != inputs_hash(inputs)) return "inputs changed";
  } catch (const InputError& e) {
    return std::string("invalid (") + e.what() + ")";
  }
  return std::nullopt;
}
}  // namespace

std::optional<std::string> stale_reason(const std::filesystem::path& output, const std::string& stage,
                                        const std::string& params_hash, const std::string& build,
                                        const std::vector<std::filesystem::path>& inputs) {
  std::error_code ec;
  if (!std::filesystem::exists(output, ec)) return "no output yet";
  // In a child process: HDF5 itself may crash on a damaged file, which must then be rebuilt.
  const auto reason = run_isolated([&] { return stale_reason_here(output, stage, params_hash, build, inputs); });
  if (reason && reason->starts_with("crashed: "))
    return "invalid (reading it " + *reason + " in the HDF5 library: damaged)";
  return reason;
}


int exit_status_of(const std::function<int()>& body, const std::function<void()>& on_bad_input) {
  try {
    return body();
  } catch (const InputError& e) {
    if (*e.what()) std::cerr << "isolayer: " << e.what() << "\n";
    if (on_bad_input) on_bad_input();
    return kExitBadInput;
  } catch (const IoError& e) {
    std::cerr << "isolayer: " << e.what() << "\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "isolayer: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

int verify_run(const RunOptions& o) {
  set_log_prefix("isolayer");
  set_log_quiet(o.quiet);
  return exit_status_of([&] {
    std::error_code ec;
    if (!std::filesystem::is_directory(o.out_dir, ec)) throw InputError(o.out_dir.string() + ": not a run directory");
    for (const char* name : {"post.h5", "field.h5"})
      if (!std::filesystem::is_regular_file(o.out_dir / name, ec))
        throw InputError((o.out_dir / name).string() + ": no such file (run `isolayer run` into this directory first)");
    const auto lock = lock_run_folder(o.out_dir);
    std::vector<std::string> args = {(o.out_dir / "post.h5").string(), (o.out_dir / "field.h5").string(), "-o",
                                     (o.out_dir / "verify.h5").string()};
    const auto more = common_args(o);
    args.insert(args.end(), more.begin(), more.end());
    if (o.threads > 0) args.insert(args.end(), {"--threads", std::to_string(o.threads)});
    if (o.quiet) args.push_back("--quiet");
    const ChildResult r = run_child(executable_dir() / "isolayer-verify", args, false);
    if (r.exit_status != 0 && r.exit_status != kExitPlanRejected)
      return r.exit_status == kExitBadInput ? kExitBadInput : kExitInternal;
    const auto report_file = o.out_dir / "report.json";
    nlohmann::json report = nlohmann::json::object();
    if (std::filesystem::is_regular_file(report_file, ec)) {
      std::ifstream in(report_file);
      report = nlohmann::json::parse(in, nullptr, false);
      if (!report.is_object()) throw InputError(report_file.string() + ": is not a JSON object");
    }
    const nlohmann::json fragment = report_fragment(o.out_dir / "verify.h5");
    merge_report(report, fragment);
    write_report(report_file, report);
    for (const auto& line : summary_lines(fragment)) log_line(line);
    if (const auto rejection = plan_rejection(report, o.out_dir)) {
      std::cerr << "isolayer: " << *rejection << "\n";
      return kExitPlanRejected;
    }
    return kExitOk;
  });
}

std::vector<StageStatus> pipeline_status(const RunOptions& o) {
  const PipelineConfig config = load_pipeline(o.pipeline, o.overrides);
  check_sections(config);
  std::vector<StageStatus> out;
  for (const auto& s : plan(o, config)) {
    StageStatus st;
    st.stage = s.entry.name;
    st.inputs = s.entry.inputs;
    st.output = s.output;
    st.inputs_checked = !o.mesh.empty() || std::find(st.inputs.begin(), st.inputs.end(), "mesh") == st.inputs.end();
    if (st.inputs_checked) {
      st.stale = stale_reason(s.output, s.entry.name, s.params_hash, s.build, s.inputs);
    } else {
      // stale_reason compares the inputs last, so against no inputs at all "inputs changed"
      // means that every other check passed.
      st.stale = stale_reason(s.output, s.entry.name, s.params_hash, s.build, {});
      if (st.stale == "inputs changed") st.stale.reset();
    }
    out.push_back(std::move(st));
  }
  return out;
}

int run_pipeline(const RunOptions& o) {
  set_log_prefix("isolayer");
  set_log_quiet(o.quiet);
  const auto start = std::chrono::steady_clock::now();
  bool created_dir = false;
  // Input refused: the run folder this run made goes again (nothing partial is left behind).
  const auto remove_created_dir = [&] {
    std::error_code ec;
    if (created_dir) std::filesystem::remove(o.out_dir, ec);
  };
  return exit_status_of([&] {
    const PipelineConfig config = load_pipeline(o.pipeline, o.overrides);
    check_sections(config);
    (void)resolve_process_params(config);
    const Params machine_params = machine::resolve_machine_params(config);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(o.mesh, ec))
      throw InputError(o.mesh.string() + (std::filesystem::is_directory(o.mesh, ec) ? ": is a directory, not a mesh file"
                                          : std::filesystem::exists(o.mesh, ec)   ? ": is not a regular file"
                                                                                  : ": no such file"));
    check_run_folder(o.out_dir);
    const std::vector<PlannedStage> stages = plan(o, config);
    const auto known = [&](const std::optional<std::string>& name, const char* flag) {
      if (!name) return;
      for (const auto& s : stages)
        if (s.entry.name == *name) return;
      throw InputError(std::string(flag) + " " + *name + ": not a stage of " + config.source);
    };
    known(o.from, "--from");
    known(o.only, "--only");

    if (!std::filesystem::exists(o.out_dir, ec)) {
      std::filesystem::create_directories(o.out_dir, ec);
      if (ec) throw InputError(o.out_dir.string() + ": cannot create the run folder (" + ec.message() + ")");
      created_dir = true;
    }
    std::unique_ptr<FolderLock> lock;
    try {
      lock = lock_run_folder(o.out_dir);
    } catch (const InputError&) {
      if (created_dir) std::filesystem::remove(o.out_dir, ec);
      created_dir = false;  // another run may have made it meanwhile: leave it
      throw;
    }
    remove_stale_temporaries(o.out_dir);

    nlohmann::json report = nlohmann::json::object();
    nlohmann::json timing = nlohmann::json::object();
    bool forcing = o.force && !o.from;
    for (const auto& s : stages) {
      const std::string& name = s.entry.name;
      if (o.from && *o.from == name) forcing = true;
      if (o.only && *o.only != name) {
        if (std::filesystem::exists(s.output, ec)) merge_report(report, report_fragment(s.output));
        continue;
      }
      const auto reason = stale_reason(s.output, name, s.params_hash, s.build, s.inputs);
      if (!reason && !forcing) {
        log_line(name + ": up to date");
      } else {
        log_line(name + ": running (" + (reason ? *reason : std::string("forced")) + ")");
        std::vector<std::string> args;
        for (const auto& in : s.inputs) args.push_back(in.string());
        args.insert(args.end(), {"-o", s.output.string()});
        const auto more = common_args(o);
        args.insert(args.end(), more.begin(), more.end());
        if (o.threads > 0) args.insert(args.end(), {"--threads", std::to_string(o.threads)});
        if (o.quiet) args.push_back("--quiet");
        const auto t0 = std::chrono::steady_clock::now();
        const ChildResult r = run_child(s.executable, args, false);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // Status 3: the stage wrote its output, and the plan fails its verification; the
        // report below says so and the run ends with 3.
        if (r.exit_status != 0 && r.exit_status != kExitPlanRejected) {
          std::cerr << "isolayer: stage " << name << " failed (exit status " << r.exit_status << ")\n";
          lock.reset();
          if (created_dir) std::filesystem::remove(o.out_dir, ec);  // only if still empty
          return r.exit_status == kExitBadInput ? kExitBadInput : kExitInternal;
        }
        timing[name] = seconds;
        log_line(name + ": " + seconds_text(seconds));
      }
      merge_report(report, report_fragment(s.output));
      report["params"][name] = s.params;
    }
    if (!stages.empty()) report["params"]["process"] = stages.front().process;
    for (const auto& entry : machine_params.values())
      std::visit([&](const auto& x) { report["params"]["machine"][entry.first] = x; }, entry.second);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    timing["total"] = total;
    report["timing_s"] = timing;
    report["tool_version"] = kToolVersion;
    write_report(o.out_dir / "report.json", report);
    for (const auto& line : summary_lines(report)) log_line(line);
    log_line("done in " + seconds_text(total) + ": " + (o.out_dir / "report.json").string());
    if (const auto rejection = plan_rejection(report, o.out_dir)) {
      // The verify stage has listed the failures when it ran now; from an earlier run, say them here.
      const bool listed = timing.contains("verify") && rejection->find(" fails verification") != std::string::npos;
      std::cerr << "isolayer: " << (listed ? rejection->substr(0, rejection->find(':')) : *rejection) << "\n";
      return kExitPlanRejected;
    }
    return kExitOk;
  }, remove_created_dir);
}

}  // namespace isolayer::run
