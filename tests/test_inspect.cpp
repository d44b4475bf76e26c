// Seeing the plan: `isolayer inspect` on every artefact kind of a demo run and on run
// directories finished or not, the XDMF sidecars checked against their artefacts and opened
// by ParaView's own reader (Debian's pvbatch: the test fails without it), and the PNG plots.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/file.h>
#include <unistd.h>

#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <set>

#include "cli.h"
#include "external.h"
#include "h5file.h"
#include "xdmf.h"

using namespace isolayer;
using nlohmann::json;

namespace {

// The artefacts that hold meshes, loops or strokes, and so have an XDMF sidecar for ParaView.
const std::set<std::string> kGeometryArtefacts = {"field", "contours", "fill", "layers", "slice", "path"};

std::string demo_part() { return std::string(ISOLAYER_SOURCE_DIR) + "/data/demo/mushroom.stl"; }

// One demo run shared by every test of this file (each runs in its own process): the runner
// resumes it, so only the first test pays for the stages. A lock keeps parallel tests from
// running it at once.
std::filesystem::path demo_run() {
  static const std::filesystem::path dir = [] {
    const auto root = std::filesystem::path(ISOLAYER_BIN_DIR).parent_path() / "test-runs";
    std::filesystem::create_directories(root);
    const int lock = ::open((root / "demo.lock").c_str(), O_CREAT | O_RDWR, 0644);
    ::flock(lock, LOCK_EX);
    const auto r = test::run_program("isolayer", {"run", demo_part(), "-o", (root / "demo").string(), "-q"},
                                     {"SOURCE_DATE_EPOCH=1700000000"});
    ::flock(lock, LOCK_UN);
    ::close(lock);
    // A finished run either way: exit 3 says the plan fails its verification, which is not what is tested here.
    EXPECT_TRUE(r.status == 0 || r.status == 3) << r.err;
    return root / "demo";
  }();
  return dir;
}

// A copy of the demo run that a test may change.
std::filesystem::path demo_copy() {
  const auto dir = test::temp_dir("inspect") / "run";
  std::filesystem::copy(demo_run(), dir, std::filesystem::copy_options::recursive);
  return dir;
}

std::vector<std::filesystem::path> files_ending(const std::filesystem::path& dir, const std::string& ext) {
  std::vector<std::filesystem::path> out;
  for (const auto& name : test::files_in(dir))
    if (name.ends_with(ext)) out.push_back(dir / name);
  return out;
}

json inspect_json(const std::vector<std::string>& args) {
  std::vector<std::string> a = {"inspect"};
  a.insert(a.end(), args.begin(), args.end());
  a.push_back("--json");
  const auto r = test::run_program("isolayer", a);
  EXPECT_EQ(r.status, 0) << r.err;
  return r.status == 0 ? json::parse(r.out) : json::object();
}

void expect_one_line_error(const test::Run& r, const std::string& names) {
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(names), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

const json& stage_entry(const json& dir, const std::string& stage) {
  for (const auto& s : dir["stages"])
    if (s["stage"] == stage) return s;
  static const json none;
  ADD_FAILURE() << "no stage " << stage << " in " << dir.dump();
  return none;
}

}  // namespace

TEST(InspectArtefact, ShowsWhatEveryArtefactOfARunHolds) {
  const auto artefacts = files_ending(demo_run(), ".h5");
  ASSERT_GE(artefacts.size(), 5u);  // field, contours, fill, harmonic (layers), slice, and what follows
  std::set<std::string> kinds;
  for (const auto& file : artefacts) {
    SCOPED_TRACE(file.filename().string());
    const json j = inspect_json({file.string()});
    const h5::Reader r(file);
    kinds.insert(j["artefact"].get<std::string>());
    EXPECT_EQ(j["artefact"], r.string_attribute("", h5::kAttrArtefact).value());
    EXPECT_TRUE(j["valid"].get<bool>()) << j.value("problem", "");
    // Provenance: the stage named after the file, and every hash the runner compares.
    EXPECT_EQ(j["provenance"][h5::kAttrStage], file.stem().string());
    for (const char* k : {h5::kAttrToolVersion, h5::kAttrBuild, h5::kAttrInputsHash, h5::kAttrParamsHash,
                          h5::kAttrContentHash, h5::kAttrCreated})
      EXPECT_FALSE(j["provenance"].value(k, "").empty()) << k;
    EXPECT_FALSE(j["params"].empty());
    // Every dataset, with the shape and unit the file has, and a description.
    const auto datasets = r.datasets();
    ASSERT_EQ(j["datasets"].size(), datasets.size());
    for (std::size_t i = 0; i < datasets.size(); ++i) {
      EXPECT_EQ(j["datasets"][i]["path"], datasets[i].path);
      EXPECT_EQ(j["datasets"][i]["shape"].get<h5::Shape>(), datasets[i].shape);
      EXPECT_EQ(j["datasets"][i]["unit"], datasets[i].unit);
      EXPECT_FALSE(j["datasets"][i]["description"].get<std::string>().empty()) << datasets[i].path;
    }
    // Key figures: the report fragment as the file carries it.
    EXPECT_EQ(j["report"], json::parse(r.string_attribute("", "report").value_or("{}")));
    // Every artefact with geometry has a sidecar that names only datasets it has.
    const bool geometry = kGeometryArtefacts.count(j["artefact"].get<std::string>()) > 0;
    EXPECT_EQ(j["sidecar"]["file"].is_null(), !geometry) << j["sidecar"].dump();
    if (!j["sidecar"]["file"].is_null()) {
      EXPECT_TRUE(j["sidecar"]["problems"].empty()) << j["sidecar"].dump();
      EXPECT_GT(j["sidecar"].value("items", 0), 0);
    }
    // The text form says the same.
    const auto text = test::run_program("isolayer", {"inspect", file.string()});
    ASSERT_EQ(text.status, 0) << text.err;
    EXPECT_NE(text.out.find("passes its schema and checksums"), std::string::npos) << text.out;
    for (const auto& d : datasets) EXPECT_NE(text.out.find(d.path.substr(d.path.rfind('/') + 1)), std::string::npos) << d.path;
  }
  for (const char* kind : {"field", "contours", "fill", "layers", "slice"}) EXPECT_EQ(kinds.count(kind), 1u) << kind;
}

TEST(InspectArtefact, SliceKeyFiguresAreThoseOfTheReport) {
  const auto run = demo_run();
  const auto report = json::parse(test::read_text(run / "report.json"));
  const auto r = test::run_program("isolayer", {"inspect", (run / "slice.h5").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto shows = [&](const std::string& key, const json& value) {
    std::string v = value.dump();
    if (value.is_number_float()) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", value.get<double>());
      v = buf;
    }
    EXPECT_NE(r.out.find(key + " = " + v + "\n"), std::string::npos) << key << " = " << v << " in\n" << r.out;
  };
  shows("layers.count", report["layers"]["count"]);
  shows("layers.thickness_mm.min", report["layers"]["thickness_mm"]["min"]);
  shows("layers.thickness_mm.max", report["layers"]["thickness_mm"]["max"]);
  shows("ht.curved.fraction_above", report["ht"]["curved"]["fraction_above"]);
  shows("ht.planar.fraction_above", report["ht"]["planar"]["fraction_above"]);
  shows("ht.threshold", report["ht"]["threshold"]);
  // Which method made the layers: slice.h5's layers_method, in the file's view and the run's.
  EXPECT_NE(r.out.find("\nlayers      " + report["layers"]["method"].get<std::string>() + " ("), std::string::npos) << r.out;
  const json dir = inspect_json({run.string()});
  EXPECT_EQ(stage_entry(dir, "slice")["layers_method"], report["layers"]["method"]);
  const auto text = test::run_program("isolayer", {"inspect", run.string()});
  EXPECT_NE(text.out.find("; layers: " + report["layers"]["method"].get<std::string>()), std::string::npos) << text.out;
}

TEST(InspectArtefact, ACorruptDatasetIsShownNotHidden) {
  const auto dir = demo_copy();
  const auto file = dir / "field.h5";
  haddr_t offset;
  {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, "field/delta", H5P_DEFAULT);
    offset = H5Dget_offset(d);
    H5Dclose(d);
    H5Fclose(f);
  }
  ASSERT_NE(offset, HADDR_UNDEF);
  std::string bytes = test::read_text(file);
  bytes[offset + 8] ^= 0x5a;  // a byte of δ*'s data
  test::write_text(file, bytes);
  const json j = inspect_json({file.string()});
  EXPECT_FALSE(j["valid"].get<bool>());
  EXPECT_NE(j["problem"].get<std::string>().find("field/delta is corrupt"), std::string::npos) << j["problem"];
  EXPECT_EQ(stage_entry(inspect_json({dir.string()}), "field")["state"], "stale");
}

TEST(InspectArtefact, BadPathsAreOneLineAndStatusTwo) {
  const auto dir = test::temp_dir("badpath");
  expect_one_line_error(test::run_program("isolayer", {"inspect", (dir / "none.h5").string()}), "none.h5: no such file");
  test::write_text(dir / "text.h5", "not hdf5\n");
  expect_one_line_error(test::run_program("isolayer", {"inspect", (dir / "text.h5").string()}), "text.h5: not an HDF5 file");
  const hid_t f = H5Fcreate((dir / "plain.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(f);
  expect_one_line_error(test::run_program("isolayer", {"inspect", (dir / "plain.h5").string()}),
                        "plain.h5: not an isolayer artefact");
  expect_one_line_error(test::run_program("isolayer", {"inspect", demo_run().string(), "--mesh", (dir / "none.stl").string()}),
                        "none.stl: no such file");
  expect_one_line_error(test::run_program("isolayer", {"inspect", demo_run().string(), "--set", "fill.nope=1"}), "nope");
}

TEST(InspectRunDir, SaysWhichStagesAreDoneFreshOrStaleAndWhy) {
  const auto dir = demo_copy();
  const json fresh = inspect_json({dir.string(), "--mesh", demo_part()});
  ASSERT_FALSE(fresh["stages"].empty());
  for (const auto& s : fresh["stages"]) {
    EXPECT_EQ(s["state"], "fresh") << s.dump();
    EXPECT_TRUE(s["inputs_checked"].get<bool>());
  }
  EXPECT_TRUE(fresh["files"].get<std::vector<std::string>>().size() > 0);  // report.json and the sidecars
  // Without the mesh: all else is checked, and it says the mesh was not.
  const json no_mesh = inspect_json({dir.string()});
  EXPECT_EQ(stage_entry(no_mesh, "field")["state"], "fresh");
  EXPECT_FALSE(stage_entry(no_mesh, "field")["inputs_checked"].get<bool>());
  EXPECT_TRUE(stage_entry(no_mesh, "contours")["inputs_checked"].get<bool>());
  // Another mesh: the field is stale because its input changed.
  test::write_text(dir.parent_path() / "other.stl", test::read_text(demo_part()) + " ");
  const json other = inspect_json({dir.string(), "--mesh", (dir.parent_path() / "other.stl").string()});
  EXPECT_EQ(stage_entry(other, "field")["reason"], "inputs changed");
  // A parameter changed: that stage is stale, and the ones after it wait on it.
  const json changed = inspect_json({dir.string(), "--set", "fill.chordal_error_mm=0.1"});
  EXPECT_EQ(stage_entry(changed, "fill")["state"], "stale");
  EXPECT_EQ(stage_entry(changed, "fill")["reason"], "parameters changed");
  EXPECT_EQ(stage_entry(changed, "harmonic")["state"], "fresh");
  EXPECT_EQ(stage_entry(changed, "harmonic")["waits_on"], json::array({"fill"}));
  EXPECT_EQ(stage_entry(changed, "contours")["waits_on"], json::array());
  // A half-finished run: the last output missing, a killed stage's temporary left behind.
  std::filesystem::remove(dir / "slice.h5");
  test::write_text(dir / "slice.h5.tmp-4242", "partial");
  const json half = inspect_json({dir.string()});
  EXPECT_EQ(stage_entry(half, "slice")["state"], "missing");
  EXPECT_EQ(half["temporaries"], json::array({"slice.h5.tmp-4242"}));
  const auto text = test::run_program("isolayer", {"inspect", dir.string(), "--set", "fill.chordal_error_mm=0.1"});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("stale: parameters changed"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("not run yet"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("slice.h5.tmp-4242"), std::string::npos) << text.out;
}

TEST(Sidecars, NameOnlyDatasetsTheArtefactHasWithTheirShapes) {
  for (const auto& sidecar : files_ending(demo_run(), ".xmf")) {
    const auto file = std::filesystem::path(sidecar).replace_extension(".h5");
    const auto c = xdmf::check_sidecar(file);
    EXPECT_TRUE(c.problems.empty()) << file << ": " << c.problems.front();
    EXPECT_GE(c.grids, 1u) << file;
    EXPECT_GE(c.items, 2u) << file;  // connectivity and geometry at least
  }
  // The check sees a wrong shape, a missing dataset and another file.
  const auto dir = demo_copy();
  std::string xml = test::read_text(dir / "field.xmf");
  const auto swap = [&](const std::string& from, const std::string& to) {
    const auto at = xml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    xml.replace(at, from.size(), to);
  };
  const auto faces = h5::Reader(dir / "field.h5").info("mesh/faces").shape[0];
  swap("Dimensions=\"" + std::to_string(faces) + " 3\"", "Dimensions=\"" + std::to_string(faces - 1) + " 3\"");
  swap("field.h5:/field/delta", "field.h5:/field/nothing");
  swap("field.h5:/mesh/vertex_normals", "other.h5:/mesh/vertex_normals");
  test::write_text(dir / "field.xmf", xml);
  const auto c = xdmf::check_sidecar(dir / "field.h5");
  ASSERT_EQ(c.problems.size(), 3u);
  EXPECT_NE(c.problems[0].find("mesh/faces is stated"), std::string::npos) << c.problems[0];
  EXPECT_NE(c.problems[1].find("field/nothing is not in field.h5"), std::string::npos) << c.problems[1];
  EXPECT_NE(c.problems[2].find("refers to other.h5"), std::string::npos) << c.problems[2];
}

TEST(Sidecars, ParaViewLoadsEveryOneWithTheArtefactsValues) {
  const auto sidecars = files_ending(demo_run(), ".xmf");
  ASSERT_GE(sidecars.size(), 5u);
  std::vector<std::string> argv = {"/usr/bin/pvbatch", std::string(ISOLAYER_SOURCE_DIR) + "/tests/xdmf_paraview_check.py"};
  for (const auto& s : sidecars) argv.push_back(s.string());
  const auto r = test::run_external(argv);
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  for (const auto& s : sidecars) EXPECT_NE(r.out.find("ok " + s.filename().string()), std::string::npos) << r.out;
}

TEST(Plots, ARunWithPlotsWritesThePictures) {
  const auto dir = demo_copy();
  const auto r = test::run_program("isolayer", {"run", demo_part(), "-o", dir.string(), "-q", "--plots"},
                                   {"SOURCE_DATE_EPOCH=1700000000"});
  // The plots are drawn for a plan that fails its verification (exit 3) too.
  ASSERT_TRUE(r.status == 0 || r.status == 3) << r.err;
  for (const char* png : {"ht_histograms.png", "thickness_per_layer.png", "layers.png", "field.png"}) {
    SCOPED_TRACE(png);
    const test::Image image = test::read_png(dir / png);
    EXPECT_GT(image.width, 600);
    EXPECT_GT(image.height, 300);
    const test::PixelStats s = test::pixel_stats(image);
    EXPECT_GT(s.non_white, 0.03);
    EXPECT_GT(s.distinct_colours, 50u);
  }
  // Nothing to plot is bad input.
  const auto empty = test::temp_dir("noplots");
  const auto none = test::run_program("isolayer", {"plots", empty.string()});
  EXPECT_EQ(none.status, 2) << none.err;
  EXPECT_NE(none.err.find("holds neither slice.h5 nor field.h5"), std::string::npos) << none.err;
  EXPECT_TRUE(test::files_in(empty).empty());
}
