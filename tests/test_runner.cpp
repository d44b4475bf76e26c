// The runner: resume, staleness, parameter checks, kill-and-restart, corrupted artefacts.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli.h"
#include "h5file.h"
#include "hash.h"

#include <regex>

extern char** environ;

using namespace isolayer;

namespace {

const std::string kEpoch = "SOURCE_DATE_EPOCH=1700000000";

// The embedded demo part: small, with a real overhang, every stage runs on it in seconds.
std::string demo_part() { return std::string(ISOLAYER_SOURCE_DIR) + "/data/demo/mushroom.stl"; }

test::Run run(const std::filesystem::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"run", demo_part(), "-o", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return test::run_program("isolayer", args, {kEpoch});
}

// Starts the runner, kills it with SIGKILL after `delay`, waits for it.
void run_and_kill(const std::filesystem::path& out, std::chrono::milliseconds delay) {
  const std::string bin = std::string(ISOLAYER_BIN_DIR) + "/isolayer";
  std::vector<std::string> args = {bin, "run", demo_part(), "-o", out.string(), "-q"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  pid_t pid;
  ASSERT_EQ(posix_spawn(&pid, bin.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  std::this_thread::sleep_for(delay);
  kill(pid, SIGKILL);
  int status;
  waitpid(pid, &status, 0);
}

}  // namespace

TEST(Runner, RunsThenResumesWithoutRedoingWork) {
  const auto out = test::temp_dir("runner") / "out";
  const auto first = run(out);
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_EQ(test::files_in(out),
            (std::vector<std::string>{"contours.h5", "contours.xmf", "field.h5", "field.xmf", "fill.h5", "fill.xmf",
                                      "harmonic.h5", "harmonic.xmf", "report.json", "slice.h5", "slice.xmf"}));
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

  const auto second = run(out);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_NE(second.err.find("field: up to date"), std::string::npos) << second.err;
  EXPECT_EQ(hash_file(out / "field.h5"), before);

  const auto changed = run(out, {"--set", "field.heat_time_factor=2"});
  ASSERT_EQ(changed.status, 0) << changed.err;
  EXPECT_NE(changed.err.find("field: running (parameters changed)"), std::string::npos) << changed.err;
  EXPECT_NE(hash_file(out / "field.h5"), before);

  const auto forced = run(out, {"--set", "field.heat_time_factor=2", "--force"});
  EXPECT_NE(forced.err.find("field: running (forced)"), std::string::npos) << forced.err;
  const auto from = run(out, {"--set", "field.heat_time_factor=2", "--from", "field"});
  EXPECT_NE(from.err.find("field: running (forced)"), std::string::npos) << from.err;
}

TEST(Runner, ACorruptedArtefactIsRebuiltNotTrusted) {
  const auto out = test::temp_dir("corrupt") / "out";
  ASSERT_EQ(run(out).status, 0);
  const auto good = hash_file(out / "field.h5");
  std::string bytes = test::read_text(out / "field.h5");
  bytes[bytes.size() / 2] ^= 0x5a;
  test::write_text(out / "field.h5", bytes);
  const auto again = run(out);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("field: running (invalid"), std::string::npos) << again.err;
  EXPECT_EQ(hash_file(out / "field.h5"), good);
}

TEST(Runner, KilledAtAnyMomentThenRestartedGivesIdenticalOutput) {
  const auto clean = test::temp_dir("clean") / "out";
  ASSERT_EQ(run(clean).status, 0);
  const auto artefacts = test::files_in(clean);
  // Moments spread over the whole run (about four seconds for the demo part on two cores).
  for (int ms : {0, 10, 40, 100, 200, 350, 500, 800, 1200, 1800, 2500, 3300}) {
    const auto out = test::temp_dir("killed") / "out";
    run_and_kill(out, std::chrono::milliseconds(ms));
    const auto resumed = run(out);
    ASSERT_EQ(resumed.status, 0) << "killed after " << ms << " ms: " << resumed.err;
    for (const auto& f : artefacts)
      if (f.ends_with(".h5")) EXPECT_EQ(hash_file(out / f), hash_file(clean / f)) << f << ", killed after " << ms << " ms";
    for (const auto& f : test::files_in(out)) EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;
  }
}

TEST(Runner, BadParametersAreRefusedBeforeAnythingRuns) {
  const auto dir = test::temp_dir("badparams");
  const auto out = dir / "out";
  auto r = run(out, {"--set", "process.tau0_mm=-1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("process.tau0_mm"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  r = run(out, {"--set", "field.no_such_key=1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown parameter 'field.no_such_key'"), std::string::npos) << r.err;
  r = run(out, {"--set", "slicer.speed=1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown section [slicer]"), std::string::npos) << r.err;
  r = run(out, {"--only", "nothing"});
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
  ASSERT_EQ(run(out).status, 0);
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
  ASSERT_EQ(run(out).status, 0);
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
