// The runner: resume, staleness, parameter checks, kill-and-restart, corrupted artefacts.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <nlohmann/json.hpp>
#include <thread>

#include "child_process.h"
#include "folder_lock.h"
#include "cli.h"
#include "h5file.h"
#include "hash.h"
#include "params.h"

#include <regex>

extern char** environ;

using namespace isolayer;

namespace {

const std::string kEpoch = "SOURCE_DATE_EPOCH=1700000000";

// The embedded demo part: small, with a real overhang, every stage runs on it in seconds.
std::string demo_part() { return std::string(ISOLAYER_SOURCE_DIR) + "/data/demo/mushroom.stl"; }

// The demo as the README runs it: on volume layers (on surface layers the demo's plan fails,
// its head buried in the cap's underside, README). Its plan is accepted whatever its
// verification says: these tests are about the runner (Runner.FailingVerification* is about
// the verdict).
const std::vector<std::string> kDemoSets = {"--set", "slice.layers=volume", "--set", "verify.accept=true"};
test::Run run_demo(const std::filesystem::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"run", demo_part(), "-o", out.string()};
  args.insert(args.end(), kDemoSets.begin(), kDemoSets.end());
  args.insert(args.end(), extra.begin(), extra.end());
  return test::run_program("isolayer", args, {kEpoch});
}

// Starts the runner with its stderr on a pipe and waits for the line saying `stage` is
// running (or, where `stage` is up to date, for the next stage that runs), lets it run
// `delay` more and kills it with SIGKILL (its stage process dies with it: PR_SET_PDEATHSIG).
// Returns false when the run ended before that moment came.
bool run_and_kill(const std::filesystem::path& out, const std::string& stage, std::chrono::milliseconds delay) {
  const std::string bin = std::string(ISOLAYER_BIN_DIR) + "/isolayer";
  std::vector<std::string> args = {bin, "run", demo_part(), "-o", out.string()};
  args.insert(args.end(), kDemoSets.begin(), kDemoSets.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  int fd[2];
  EXPECT_EQ(pipe(fd), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fd[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fd[0]);
  pid_t pid;
  EXPECT_EQ(posix_spawn(&pid, bin.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  close(fd[1]);
  FILE* err = fdopen(fd[0], "r");
  bool due = false, killed = false;
  char line[4096];
  while (fgets(line, sizeof line, err)) {
    const std::string l = line;
    if (l.find(" " + stage + ": up to date") != std::string::npos) due = true;  // kill in the next stage instead
    if (l.find(": running") != std::string::npos && (due || l.find(" " + stage + ": running") != std::string::npos)) {
      std::this_thread::sleep_for(delay);
      kill(pid, SIGKILL);
      killed = true;
      break;
    }
  }
  int status;
  waitpid(pid, &status, 0);
  fclose(err);
  return killed && WIFSIGNALED(status);
}

// Every file of `a` and `b` byte for byte (report.json without its timings), and the same
// file names; the final output of the pipeline (print.gcode, once post is a stage) among them.
void expect_same_outputs(const std::filesystem::path& a, const std::filesystem::path& b, const std::string& what) {
  const auto files = test::files_in(a);
  EXPECT_EQ(test::files_in(b), files) << what;
  for (const auto& f : files) {
    if (f == "report.json") {
      auto ra = nlohmann::json::parse(test::read_text(a / f)), rb = nlohmann::json::parse(test::read_text(b / f));
      ra.erase("timing_s"), rb.erase("timing_s");
      EXPECT_EQ(ra, rb) << f << ", " << what;
    } else {
      EXPECT_EQ(hash_file(a / f), hash_file(b / f)) << f << ", " << what;
    }
  }
  for (const auto& stage : load_pipeline({}, {}).stages) {
    EXPECT_TRUE(std::filesystem::exists(a / (stage.name + ".h5"))) << stage.name;
    if (stage.name == "post") EXPECT_TRUE(std::filesystem::exists(a / "print.gcode"));
  }
}

}  // namespace

TEST(Runner, RunsThenResumesWithoutRedoingWork) {
  const auto out = test::temp_dir("runner") / "out";
  const auto first = run_demo(out);
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_EQ(test::files_in(out),
            (std::vector<std::string>{"contours.h5", "contours.xmf", "field.h5", "field.xmf", "fill.h5", "fill.xmf",
                                      "harmonic.h5", "harmonic.xmf", "path.h5", "path.xmf", "post.h5", "print.bc.gcode",
                                      "print.gcode", "print.html", "print.verify.js", "report.json", "slice.h5", "slice.xmf",
                                      "verify.h5"}));
  EXPECT_TRUE(nlohmann::json::parse(test::read_text(out / "report.json"))["gcode"].contains("estimated_time_s"));
  // The viewer: post's page names the layer method; verify's script beside it names the G*-code it judged.
  EXPECT_NE(test::read_text(out / "print.html").find("\"layers_method\":\"volume\""), std::string::npos);
  EXPECT_NE(test::read_text(out / "print.verify.js").find("\"gcode_hash\":\"" + hex64(hash_file(out / "print.gcode")) + "\""),
            std::string::npos);
  const auto report = nlohmann::json::parse(test::read_text(out / "report.json"));
  EXPECT_EQ(report["model"]["file"], "mushroom.stl");
  EXPECT_EQ(report["model"]["genus"], 0);
  EXPECT_GT(report["model"]["volume_mm3"].get<double>(), 0);
  EXPECT_NEAR(report["model"]["height_mm"].get<double>(), 19.0, 0.01);
  EXPECT_EQ(report["layers"]["intersections"], 0);
  EXPECT_TRUE(report["ht"]["curved"].contains("fraction_above"));
  EXPECT_TRUE(report["ht"]["planar"].contains("layer_count"));
  EXPECT_EQ(report["params"]["process"]["tau0_mm"], 0.5);
  EXPECT_EQ(report["params"]["field"]["method"], "heat");
  EXPECT_TRUE(report["timing_s"].contains("field"));
  EXPECT_TRUE(report["timing_s"].contains("total"));
  const auto before = hash_file(out / "field.h5");

  const auto second = run_demo(out);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_NE(second.err.find("field: up to date"), std::string::npos) << second.err;
  EXPECT_NE(second.err.find("verify: up to date"), std::string::npos) << second.err;
  EXPECT_EQ(hash_file(out / "field.h5"), before);
  // The viewer's script is verify's side file: gone, verify runs again (and nothing before it).
  const std::string script = test::read_text(out / "print.verify.js");
  std::filesystem::remove(out / "print.verify.js");
  const auto rescripted = run_demo(out);
  ASSERT_EQ(rescripted.status, 0) << rescripted.err;
  EXPECT_NE(rescripted.err.find("verify: running (side file print.verify.js is missing)"), std::string::npos) << rescripted.err;
  EXPECT_NE(rescripted.err.find("post: up to date"), std::string::npos) << rescripted.err;
  EXPECT_EQ(test::read_text(out / "print.verify.js"), script);

  const auto changed = run_demo(out, {"--set", "field.base_angle_deg=2"});
  ASSERT_EQ(changed.status, 0) << changed.err;
  EXPECT_NE(changed.err.find("field: running (parameters changed)"), std::string::npos) << changed.err;
  EXPECT_NE(hash_file(out / "field.h5"), before);

  const auto forced = run_demo(out, {"--set", "field.base_angle_deg=2", "--force"});
  EXPECT_NE(forced.err.find("field: running (forced)"), std::string::npos) << forced.err;
  const auto from = run_demo(out, {"--set", "field.base_angle_deg=2", "--from", "field"});
  EXPECT_NE(from.err.find("field: running (forced)"), std::string::npos) << from.err;
}

// A damaged field.h5 (a byte flipped, the file cut short, or the file fuzz_artefact_reader
// found, which crashes the HDF5 library when its attributes are listed) is detected and rebuilt.
TEST(Runner, ACorruptedArtefactIsRebuiltNotTrusted) {
  const auto out = test::temp_dir("corrupt") / "out";
  ASSERT_EQ(run_demo(out).status, 0);
  const auto good = hash_file(out / "field.h5");
  const std::string bytes = test::read_text(out / "field.h5");
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x5a;
  const std::string fuzzed = test::read_text(std::string(ISOLAYER_SOURCE_DIR) + "/tests/data/fuzz/hdf5_attribute_iterate_crash.h5");
  ASSERT_FALSE(fuzzed.empty());
  for (const auto& [what, damaged] : std::vector<std::pair<std::string, std::string>>{
           {"a flipped byte", flipped}, {"cut in half", bytes.substr(0, bytes.size() / 2)}, {"HDF5-crashing", fuzzed}}) {
    test::write_text(out / "field.h5", damaged);
    const auto again = run_demo(out);
    ASSERT_EQ(again.status, 0) << what << ": " << again.err;
    EXPECT_NE(again.err.find("field: running (invalid"), std::string::npos) << what << ": " << again.err;
    EXPECT_EQ(hash_file(out / "field.h5"), good) << what;
  }
}

// The runner checks existing artefacts in a child process: a crash there (the HDF5 library
// on a damaged file) is an answer, "crashed", and the runner goes on to rebuild.
TEST(Runner, ACrashWhileCheckingAnArtefactIsContained) {
  EXPECT_EQ(run::run_isolated([]() -> std::optional<std::string> {
              std::raise(SIGSEGV);
              return std::nullopt;
            }),
            "crashed: signal " + std::to_string(SIGSEGV));
  EXPECT_EQ(run::run_isolated([] { return std::optional<std::string>("parameters changed"); }), "parameters changed");
  EXPECT_EQ(run::run_isolated([] { return std::optional<std::string>(); }), std::nullopt);
}

// Twenty SIGKILLs spread over the stages of the pipeline (each stage's share by its time in
// a clean run), one after another on the same directory, each followed by a restart: after
// every kill each file that looks complete is the clean run's (writes are atomic), and the
// run that finally completes gives the clean run's files byte for byte.
TEST(Runner, KilledAtTwentyMomentsThenRestartedGivesIdenticalOutput) {
  const auto clean = test::temp_dir("clean") / "out";
  ASSERT_EQ(run_demo(clean).status, 0);
  const auto timing = nlohmann::json::parse(test::read_text(clean / "report.json"))["timing_s"];
  const auto stages = load_pipeline({}, {}).stages;
  constexpr int kMoments = 20;
  const auto out = test::temp_dir("killed") / "out";
  int kills = 0;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const std::string& stage = stages[k].name;
    const int count = kMoments / static_cast<int>(stages.size()) + (static_cast<int>(k) < kMoments % static_cast<int>(stages.size()));
    for (int j = 0; j < count; ++j) {
      // From the stage's start to 70 % of its clean time. Only in the last stage can a kill
      // come too late (the run has ended): then that stage is made to run again (its output
      // removed) and killed sooner.
      auto delay = std::chrono::milliseconds(static_cast<int>(700.0 * timing.value(stage, 0.0) * j / count));
      bool killed = false;
      std::string moment;
      for (int attempt = 0; attempt < 4 && !killed; ++attempt, delay /= 2) {
        moment = stage + " + " + std::to_string(delay.count()) + " ms";
        killed = run_and_kill(out, stage, delay);
        if (!killed) std::filesystem::remove(out / (stage + ".h5"));
      }
      EXPECT_TRUE(killed) << "the run ended before " << moment << " four times";
      kills += killed;
      for (const auto& f : test::files_in(out))
        if (f.ends_with(".h5")) EXPECT_EQ(hash_file(out / f), hash_file(clean / f)) << f << " after a kill at " << moment;
    }
  }
  EXPECT_EQ(kills, kMoments);
  const auto resumed = run_demo(out);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  expect_same_outputs(clean, out, "after 20 kills and a restart");
  for (const auto& f : test::files_in(out)) EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;
}

// The same input gives the same files byte for byte with one TBB thread and with two, in two
// separate runs (SOURCE_DATE_EPOCH fixes the one time stamp, `created`).
TEST(Runner, OneAndTwoThreadsGiveByteIdenticalOutputs) {
  const auto one = test::temp_dir("threads1") / "out";
  const auto two = test::temp_dir("threads2") / "out";
  ASSERT_EQ(run_demo(one, {"--threads", "1"}).status, 0);
  ASSERT_EQ(run_demo(two, {"--threads", "2"}).status, 0);
  expect_same_outputs(one, two, "--threads 1 against --threads 2");
}

TEST(Runner, BadParametersAreRefusedBeforeAnythingRuns) {
  const auto dir = test::temp_dir("badparams");
  const auto out = dir / "out";
  auto r = run_demo(out, {"--set", "process.tau0_mm=-1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("process.tau0_mm"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  r = run_demo(out, {"--set", "field.no_such_key=1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown parameter 'field.no_such_key'"), std::string::npos) << r.err;
  r = run_demo(out, {"--set", "slicer.speed=1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown section [slicer]"), std::string::npos) << r.err;
  r = run_demo(out, {"--only", "nothing"});
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Runner, BadMeshStopsWithTheStagesMessageAndLeavesNothing) {
  const auto dir = test::temp_dir("badmesh");
  test::write_text(dir / "open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\n");
  const auto r = test::run_program("isolayer", {"run", (dir / "open.obj").string(), "-o", (dir / "out").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("open.obj: not closed"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  const auto missing = test::run_program("isolayer", {"run", (dir / "none.stl").string(), "-o", (dir / "out").string()});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("none.stl: no such file"), std::string::npos) << missing.err;
}

TEST(Runner, XdmfSidecarsPointAtDatasetsOfTheirShape) {
  const auto out = test::temp_dir("xdmf") / "out";
  ASSERT_EQ(run_demo(out).status, 0);
  int items = 0;
  for (const char* stage : {"field", "contours", "fill", "harmonic", "slice"}) {
    const auto xmf = out / (std::string(stage) + ".xmf");
    ASSERT_TRUE(std::filesystem::exists(xmf)) << xmf;
    const std::string text = test::read_text(xmf);
    EXPECT_EQ(text.rfind("<?xml", 0), 0u);
    const h5::Reader r(out / (std::string(stage) + ".h5"));
    const std::regex item("<DataItem Dimensions=\"([0-9 ]+)\"[^>]*>([^:<]+):/([^<]+)</DataItem>");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), item); it != std::sregex_iterator(); ++it) {
      const std::string dims = (*it)[1], file = (*it)[2], dataset = (*it)[3];
      EXPECT_EQ(file, std::string(stage) + ".h5");
      ASSERT_TRUE(r.has(dataset)) << stage << ": " << dataset;
      std::string shape;
      for (auto d : r.info(dataset).shape) shape += (shape.empty() ? "" : " ") + std::to_string(d);
      EXPECT_EQ(dims, shape) << stage << ": " << dataset;
      ++items;
    }
  }
  EXPECT_GE(items, 16);
}

TEST(Runner, CurvedLayerStagesRefuseBadParametersAndMissingInputs) {
  const auto dir = test::temp_dir("stageparams");
  const auto out = dir / "out";
  ASSERT_EQ(run_demo(out).status, 0);
  // ε0 must be positive.
  auto r = test::run_program("isolayer-fill", {(out / "contours.h5").string(), "-o", (dir / "f.h5").string(),
                                               "--set", "fill.chordal_error_mm=0"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("fill.chordal_error_mm"), std::string::npos) << r.err;
  // A level outside the field's range.
  r = test::run_program("isolayer-contours", {(out / "field.h5").string(), "-o", (dir / "c.h5").string(), "--set",
                                              "contours.levels_mm=[1, 5, 1000]"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("contours.levels_mm: level 1000 is outside"), std::string::npos) << r.err;
  // A missing input artefact, and one of the wrong kind.
  r = test::run_program("isolayer-harmonic", {(dir / "none.h5").string(), (out / "field.h5").string(), "-o", (dir / "h.h5").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("none.h5: no such file"), std::string::npos) << r.err;
  r = test::run_program("isolayer-fill", {(out / "field.h5").string(), "-o", (dir / "f.h5").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is a 'field' artefact, expected 'contours'"), std::string::npos) << r.err;
  EXPECT_EQ(test::files_in(dir).size(), test::files_in(out).size() + 0u) << "no partial outputs next to the run";
}

// A plan that fails its verification is written whole, reported, and ends the run with exit
// status 3 and the reasons; again when the run is up to date, and from `isolayer verify DIR`;
// verify.accept keeps it with exit 0. (The thresholds are set so that the demo must fail.)
TEST(Runner, FailingVerificationExitsThreeWithTheReasons) {
  const auto out = test::temp_dir("runner") / "strict";
  const std::vector<std::string> strict = {"run", demo_part(), "-o", out.string(), "--set", "slice.layers=volume",
                                           "--set", "verify.max_volume_ratio=0.5", "--set", "verify.min_volume_ratio=0.4"};
  const auto first = test::run_program("isolayer", strict, {kEpoch});
  ASSERT_EQ(first.status, 3) << first.err;
  EXPECT_NE(first.err.find("deposited volume is"), std::string::npos) << first.err;
  EXPECT_NE(first.err.find("fails verification"), std::string::npos) << first.err;
  for (const char* f : {"print.gcode", "verify.h5", "report.json"}) EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  const auto report = nlohmann::json::parse(test::read_text(out / "report.json"));
  EXPECT_EQ(report["verify"]["verdict"], "fail");
  EXPECT_EQ(report["verify"]["accepted"], false);
  EXPECT_GT(report["verify"]["volume_ratio"].get<double>(), 0.5);

  const auto again = test::run_program("isolayer", strict, {kEpoch});
  EXPECT_EQ(again.status, 3) << again.err;
  EXPECT_NE(again.err.find("verify: up to date"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("deposited volume is"), std::string::npos) << again.err;

  const auto alone = test::run_program("isolayer", {"verify", out.string(), "--set", "verify.max_volume_ratio=0.5",
                                                    "--set", "verify.min_volume_ratio=0.4"});
  EXPECT_EQ(alone.status, 3) << alone.err;
  const auto lenient = test::run_program("isolayer", {"verify", out.string(), "--set", "verify.max_volume_ratio=0.5",
                                                      "--set", "verify.min_volume_ratio=0.4", "--set", "verify.accept=true"});
  EXPECT_EQ(lenient.status, 0) << lenient.err;
  EXPECT_EQ(nlohmann::json::parse(test::read_text(out / "report.json"))["verify"]["accepted"], true);
}

// Two runs started together into one folder, the second with another τ0 (issue 17): one is
// refused at once, naming the folder and the run that holds it; the other's results are whole
// and its own (report.json's parameters are its own, and every stage is up to date for it).
TEST(Runner, TwoRunsIntoOneFolderOneIsRefusedTheOtherKeepsItsOwnResults) {
  const auto out = test::temp_dir("twice") / "out";
  const std::vector<std::string> tau[2] = {{}, {"--set", "process.tau0_mm=0.55"}};
  test::Run runs[2];
  std::thread second([&] { runs[1] = run_demo(out, tau[1]); });
  runs[0] = run_demo(out, tau[0]);
  second.join();
  ASSERT_NE(runs[0].status == 0, runs[1].status == 0) << "exactly one must succeed:\n" << runs[0].err << "\n" << runs[1].err;
  const int won = runs[0].status == 0 ? 0 : 1, lost = 1 - won;
  EXPECT_EQ(runs[lost].status, 2) << runs[lost].err;
  EXPECT_EQ(std::count(runs[lost].err.begin(), runs[lost].err.end(), '\n'), 1) << runs[lost].err;
  EXPECT_TRUE(std::regex_search(runs[lost].err, std::regex("^isolayer: " + out.string() +
                                                           ": in use by another isolayer run \\((pid [0-9]+ on .+ since .+|just starting)\\)")))
      << runs[lost].err;
  const auto report = nlohmann::json::parse(test::read_text(out / "report.json"));
  EXPECT_EQ(report["params"]["process"]["tau0_mm"].get<double>(), won == 0 ? 0.5 : 0.55);
  const auto again = run_demo(out, tau[won]);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.err.find(": running"), std::string::npos) << "the winner's results were mixed with the other's:\n" << again.err;
  EXPECT_FALSE(std::filesystem::exists(out / kFolderLockName)) << "the lock file is left behind";
}

// A stage run alone takes the folder's lock too, and is refused while another process holds
// it; the message names the holder by its pid.
TEST(Runner, AStageRunAloneIsRefusedWhileTheFolderIsLocked) {
  const auto out = test::temp_dir("stage_locked");
  {
    const FolderLock held(out);
    const auto r = test::run_program("isolayer-field", {demo_part(), "-o", (out / "field.h5").string()});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("isolayer-field: " + out.string() + ": in use by another isolayer run (pid " +
                         std::to_string(::getpid()) + " on "),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(std::filesystem::exists(out / "field.h5"));
  }
  const auto r = test::run_program("isolayer-field", {demo_part(), "-o", (out / "field.h5").string()});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::files_in(out), (std::vector<std::string>{"field.h5", "field.xmf"}));
}

// A run killed (SIGKILL: nothing of it runs to release anything) leaves its record in the lock
// file; the OS has released the lock itself, and the next run takes it over with one note.
TEST(Runner, AKilledRunsStaleLockIsTakenOverWithANote) {
  const auto out = test::temp_dir("stale") / "out";
  ASSERT_TRUE(run_and_kill(out, "fill", std::chrono::milliseconds(0)));
  ASSERT_TRUE(std::filesystem::exists(out / kFolderLockName));
  const std::string record = test::read_text(out / kFolderLockName);
  EXPECT_TRUE(std::regex_search(record, std::regex("^pid [0-9]+ on .+ since .+\n$"))) << record;
  const auto resumed = run_demo(out);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("isolayer: " + out.string() + ": took over the lock of a run that is gone (" +
                             record.substr(0, record.size() - 1) + ")\n"),
            std::string::npos)
      << resumed.err;
  EXPECT_FALSE(std::filesystem::exists(out / kFolderLockName));
}

// -o checked before any stage runs: a file named as the run folder, a folder inside a file,
// a folder nobody may write into; and a stage's -o naming a directory or a missing folder.
TEST(Runner, OutputPathsThatCannotBeWrittenAreRefusedBeforeAnyStageRuns) {
  const auto dir = test::temp_dir("badout");
  test::write_text(dir / "file", "not a folder");
  auto r = run_demo(dir / "file");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "isolayer: " + (dir / "file").string() + ": is a file, not a folder (-o names the run folder)\n");
  r = run_demo(dir / "file" / "out");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "isolayer: " + (dir / "file" / "out").string() + ": cannot be made, " + (dir / "file").string() +
                       " is a file, not a folder\n");
  EXPECT_EQ(test::read_text(dir / "file"), "not a folder");

  // Root writes anywhere, so the unwritable folder is tried as user nobody.
  const auto locked = dir / "readonly";
  std::filesystem::create_directory(locked);
  std::filesystem::permissions(dir, std::filesystem::perms::all);
  std::filesystem::permissions(locked, std::filesystem::perms::owner_all | std::filesystem::perms::group_read |
                                           std::filesystem::perms::group_exec | std::filesystem::perms::others_read |
                                           std::filesystem::perms::others_exec);
  std::vector<std::string> as_nobody;
  if (::geteuid() == 0) as_nobody = {"setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"};
  for (const auto& out : {locked, locked / "out"}) {
    r = test::run_program("isolayer", {"run", demo_part(), "-o", out.string()}, {}, as_nobody);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("isolayer: " + out.string() + ": cannot ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("(Permission denied)"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("running"), std::string::npos) << "a stage ran: " << r.err;
  }
  r = test::run_program("isolayer-field", {demo_part(), "-o", (locked / "field.h5").string()}, {}, as_nobody);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err, "isolayer-field: " + locked.string() + ": cannot lock the run folder to write into it (Permission denied)\n");
  EXPECT_TRUE(test::files_in(locked).empty());

  r = test::run_program("isolayer-field", {demo_part(), "-o", dir.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "isolayer-field: " + dir.string() + ": is a directory (-o names the output file)\n");
  r = test::run_program("isolayer-field", {demo_part(), "-o", (dir / "none" / "field.h5").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "isolayer-field: " + (dir / "none").string() + ": no such folder (for the output " +
                       (dir / "none" / "field.h5").string() + ")\n");
}

namespace {

// `isolayer run` of the demo into `out` in a child whose files may not grow beyond
// `max_file_bytes` (RLIMIT_FSIZE, SIGXFSZ ignored: a write past it fails with EFBIG, as on a
// full disk). Returns its exit status and stderr.
test::Run run_demo_with_file_limit(const std::filesystem::path& out, rlim_t max_file_bytes) {
  const auto err_file = test::temp_dir("limited") / "stderr";
  const std::string bin = std::string(ISOLAYER_BIN_DIR) + "/isolayer";
  std::vector<std::string> args = {bin, "run", demo_part(), "-o", out.string()};
  args.insert(args.end(), kDemoSets.begin(), kDemoSets.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{max_file_bytes, max_file_bytes};
    setrlimit(RLIMIT_FSIZE, &limit);
    setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
    if (!freopen(err_file.c_str(), "w", stderr)) _exit(126);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  test::Run r;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = test::read_text(err_file);
  return r;
}

// What a stage says when the disk refuses its output: one line naming the file in `out` and
// the system's `reason`, then the runner's line; no temporary left; exit status 1.
void expect_io_failure(const test::Run& r, const std::filesystem::path& out, const std::string& reason) {
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("\nisolayer-[a-z]+: " + out.string() + "/[a-z0-9.]+: cannot write \\(" +
                                                  reason + "\\)\nisolayer: stage [a-z]+ failed \\(exit status 1\\)\n$")))
      << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  for (const auto& f : test::files_in(out)) EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;
}

}  // namespace

// A write the system refuses (here a file-size limit of 1 MB: fill.h5 is 1.3 MB) is reported
// with the system's reason and the file, exit 1; the run resumes afterwards to the clean run's
// files, byte for byte.
TEST(Runner, AWriteTheSystemRefusesIsReportedWithItsReasonAndTheRunResumes) {
  const auto clean = test::temp_dir("clean_io") / "out";
  ASSERT_EQ(run_demo(clean).status, 0);
  const auto out = test::temp_dir("fsize") / "out";
  const auto limited = run_demo_with_file_limit(out, 1'000'000);
  expect_io_failure(limited, out, "File too large");
  EXPECT_TRUE(std::filesystem::exists(out / "field.h5"));
  const auto resumed = run_demo(out);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("field: up to date"), std::string::npos) << resumed.err;
  expect_same_outputs(clean, out, "after a refused write and a resume");
}

// A full disk: the run folder on a tmpfs of 3 MB (where mounting one is allowed, as root).
// "No space left on device" and the file; grown to 64 MB, the run resumes to the clean files.
TEST(Runner, AFullDiskIsReportedAsSuchAndTheRunResumesOnceThereIsRoom) {
  const auto mount_point = test::temp_dir("tmpfs");
  if (std::system(("mount -t tmpfs -o size=3m tmpfs '" + mount_point.string() + "' 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "no tmpfs can be mounted here (not root); the file-size limit test stands for it";
  struct Unmount {
    std::string at;
    ~Unmount() { (void)std::system(("umount '" + at + "'").c_str()); }
  } unmount{mount_point.string()};
  const auto clean = test::temp_dir("clean_full") / "out";
  ASSERT_EQ(run_demo(clean).status, 0);
  const auto out = mount_point / "out";
  expect_io_failure(run_demo(out), out, "No space left on device");
  ASSERT_EQ(std::system(("mount -o remount,size=64m '" + mount_point.string() + "'").c_str()), 0);
  const auto resumed = run_demo(out);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  expect_same_outputs(clean, out, "after a full disk and a resume");
}
