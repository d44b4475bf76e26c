// The run's summary and verdict from report.json (stages/run/report.h): the lines a run ends
// with, the warnings of narrow patches and of curved layers no better than planar, and the
// plan's rejection (exit status 3) for failed verification or unresolved collisions.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "report.h"

using namespace isolayer;

TEST(RunSummary, TellsLayersHtPathFilamentAndTime) {
  const auto report = nlohmann::json::parse(R"({
    "layers": {"count": 75, "thickness_mm": {"min": 0.3, "median": 0.5, "max": 1.2}},
    "ht": {"threshold": 1.5, "curved": {"fraction_above": 0.0043, "p99": 1.43}, "planar": {"fraction_above": 0.042, "p99": 2.01}},
    "path": {"length_mm": 128518.7, "points": 437517, "passes": 169},
    "gcode": {"file": "print.gcode", "filament_mm": 39904.9, "extruded_volume_mm3": 95982.7, "estimated_time_s": 6660}})");
  const auto lines = run::summary_lines(report);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "layers: 75, thickness 0.30 / 0.50 / 1.20 mm (min / median / max)");
  EXPECT_EQ(lines[1], "HT > 1.50: curved 0.43 % of boundary points (p99 1.43), planar 4.20 % (p99 2.01)");
  EXPECT_EQ(lines[2], "path: 128519 mm, 437517 points, 169 passes");
  EXPECT_EQ(lines[3], "filament: 39.90 m (96.0 cm³); estimated print time 1 h 51 min; print.gcode");
  EXPECT_TRUE(run::summary_lines(nlohmann::json::object()).empty());
}

// Patches narrower than a bead are warned of where they add up to a bead's footprint (path's
// "warn"), with the figures path.narrow_patches holds.
TEST(RunSummary, WarnsOfPatchesNarrowerThanABead) {
  auto report = nlohmann::json::parse(R"({"path": {"length_mm": 5968, "points": 20195, "passes": 11,
    "narrow_patches": {"count": 29, "area_mm2": 539.89, "warn": true,
                       "largest": {"layer": 13, "patch": 13, "area_mm2": 19.1, "width_mm": 0.58, "position_mm": [11.7, -0.2, 7.0]}}}})");
  auto lines = run::summary_lines(report);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], "warning: 29 layer patches narrower than one bead are not printed (539.9 mm²; the largest 19.1 mm² at "
                      "layer 13): path.narrow_patches in report.json");
  report["path"]["narrow_patches"]["warn"] = false;  // a crest smaller than s_d²
  EXPECT_EQ(run::summary_lines(report).size(), 1u);
}

// Vertices in features thinner than a voxel and a bead (the cow's horn tip) are warned of, with
// the farthest; none, no line.
TEST(RunSummary, WarnsOfFeaturesTooThinToPrint) {
  auto report = nlohmann::json::parse(R"({"layers": {"count": 137,
    "too_thin": {"vertices": 2, "max_distance_mm": 1.1053, "worst": [54.576, 7.416, 58.213]}}})");
  auto lines = run::summary_lines(report);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], "warning: 2 vertices of the part lie in features thinner than a voxel and a bead and are not printed, "
                      "up to 1.11 mm from everything printed (the farthest at (54.6, 7.4, 58.2)): layers.too_thin in report.json");
  report["layers"]["too_thin"]["vertices"] = 0;
  EXPECT_EQ(run::summary_lines(report).size(), 1u);
}

// The head clearance's line says how many axes left the HT cone about q' -> q for the head's
// sake (the relaxed band) and how many points stay unresolved; none without the clearance.
TEST(RunSummary, SaysWhatTheHeadClearanceTurnedAndRelaxed) {
  auto report = nlohmann::json::parse(R"({"path": {"length_mm": 5968, "points": 20195, "passes": 11,
    "clearance": {"enabled": true, "points_checked": 20195, "axes_changed": 212, "max_axis_change_deg": 41.26,
                  "relaxed": 7, "max_off_support_deg": 57.04, "unresolved": 3}}})");
  auto lines = run::summary_lines(report);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], "head clearance: 212 of 20195 axes turned (largest 41.3°), 7 beyond the HT cone (up to 57.0° from "
                      "q' -> q), 3 unresolved");
  report["path"]["clearance"]["enabled"] = false;
  EXPECT_EQ(run::summary_lines(report).size(), 1u);
}

// The summary says plainly when curved layers are no better than planar ones, and gives the
// verifier's figures and verdict.
TEST(RunSummary, WarnsWhenCurvedIsNoBetterThanPlanarAndGivesTheVerdict) {
  const auto report = nlohmann::json::parse(R"({
    "ht": {"threshold": 1.5, "curved": {"fraction_above": 0.0664, "p99": 13.7}, "planar": {"fraction_above": 0.0549, "p99": 14.8}},
    "verify": {"volume_ratio": 1.361, "coverage": 0.929, "fraction_outside": 0.0973, "unsupported_area_mm2": 443.2,
               "planar_unsupported_area_mm2": 420.0, "collisions": {"material": 3000, "plate": 23}, "verdict": "fail",
               "accepted": false, "gcode": "print.gcode", "failures": ["deposited volume is 136.1 %"]}})");
  const auto lines = run::summary_lines(report);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1], "warning: these curved layers are no better than planar ones by HT (6.64 % of boundary points above 1.50 "
                      "against 5.49 %); slice.layers=volume may do better");
  // On volume layers the warning stands, without pointing to the method already in use (the
  // layers key adds its line first).
  auto on_volume = report;
  on_volume["layers"] = {{"method", "volume"}};
  EXPECT_EQ(run::summary_lines(on_volume)[2], "warning: these curved layers are no better than planar ones by HT (6.64 % of "
                                              "boundary points above 1.50 against 5.49 %)");
  EXPECT_EQ(lines[2], "verify: volume 136.1 % of the part, coverage 92.9 %, outside 9.73 %, unsupported 443 mm² (planar 420), "
                      "collisions 3023: fail");
  const auto rejection = run::plan_rejection(report, "out");
  ASSERT_TRUE(rejection);
  EXPECT_NE(rejection->find("out/print.gcode fails verification"), std::string::npos) << *rejection;
  EXPECT_NE(rejection->find("deposited volume is 136.1 %"), std::string::npos) << *rejection;
  auto accepted = report;
  accepted["verify"]["accepted"] = true;
  EXPECT_FALSE(run::plan_rejection(accepted, "out"));
  // Overhangs left by surface layers point to the volume field's layers; nothing else does.
  EXPECT_EQ(rejection->find("slice.layers=volume"), std::string::npos) << *rejection;
  auto overhangs = report;
  overhangs["layers"] = {{"method", "surface"}};
  overhangs["verify"]["failures"].push_back("unsupported bead footprint 45 mm²");
  EXPECT_NE(run::plan_rejection(overhangs, "out")->find("--set slice.layers=volume"), std::string::npos);
  overhangs["layers"]["method"] = "volume";
  EXPECT_EQ(run::plan_rejection(overhangs, "out")->find("slice.layers=volume"), std::string::npos);
}

// A path with points no supported axis keeps the head clear of rejects the plan (exit 3) unless
// machine.accept_collisions was set (collision.accepted), whatever the verifier said.
TEST(RunSummary, UnresolvedCollisionsRejectThePlanUnlessAccepted) {
  auto report = nlohmann::json::parse(R"({"collision": {"checked": 100, "repaired": 7, "unresolved": 2, "accepted": false},
                                          "verify": {"verdict": "pass", "accepted": false}})");
  const auto rejection = run::plan_rejection(report, "out");
  ASSERT_TRUE(rejection);
  EXPECT_NE(rejection->find("out/path.h5: the head cannot be kept clear at 2 points"), std::string::npos) << *rejection;
  EXPECT_NE(rejection->find("machine.accept_collisions=true"), std::string::npos) << *rejection;
  report["collision"]["accepted"] = true;
  EXPECT_FALSE(run::plan_rejection(report, "out"));
  report["collision"]["accepted"] = false;
  report["collision"]["unresolved"] = 0;
  EXPECT_FALSE(run::plan_rejection(report, "out"));
  // Post's travels without a clear route count too (its collision key adds them).
  report["collision"]["unresolved"] = 3;
  report["collision"]["travels_unresolved"] = 3;
  const auto travels = run::plan_rejection(report, "out");
  ASSERT_TRUE(travels);
  EXPECT_NE(travels->find("out/post.h5: the head cannot be kept clear at 0 points and on 3 travels"), std::string::npos) << *travels;
}
