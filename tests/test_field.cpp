// The field stage: base detection, cut, transforms, field.h5 round trip, and the models.
#include <gtest/gtest.h>

#include "cli.h"
#include "error.h"
#include "field.h"
#include "field_io.h"
#include "h5file.h"
#include "mesh_geometry.h"
#include "mesh_io.h"
#include "shapes.h"

using namespace isolayer;

TEST(FieldStage, BaseOfACylinderIsItsBottomDiskAndL0ItsRim) {
  field::FieldOptions o;
  o.remesh = field::RemeshMode::Never;
  const auto f = field::compute_field(test::cylinder(10, 20, 64, 20), o, "cyl");
  ASSERT_EQ(f.base.l0.count(), 1u);
  EXPECT_EQ(f.base.l0.offsets[1], 64);  // the 64 rim vertices
  for (auto v : f.base.l0.data) EXPECT_NEAR(std::hypot(f.mesh.V(v, 0), f.mesh.V(v, 1)), 10.0, 1e-9);
  EXPECT_NEAR(f.base.area, 64 * 0.5 * 100 * std::sin(2 * M_PI / 64), 1e-6);
}

TEST(FieldStage, TubeBaseIsAnAnnulusWithTwoLoops) {
  field::FieldOptions o;
  o.remesh = field::RemeshMode::Never;
  const auto f = field::compute_field(test::tube(5, 10, 20, 48, 20), o, "tube");
  EXPECT_EQ(f.base.l0.count(), 2u);
}

TEST(FieldStage, NoFlatBaseNamesTheOptionAndCutMakesOne) {
  // A box standing on an edge: rotated 45 degrees about x, no face is flat at the bottom.
  field::FieldOptions o;
  o.rotate_deg = {45, 0, 0};
  try {
    (void)field::compute_field(test::box(-10, -10, -10, 10, 10, 10), o, "tilted.stl");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tilted.stl: no flat base"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("field.cut_base_z"), std::string::npos) << e.what();
  }
  o.cut_base_z = -10.0;
  const auto f = field::compute_field(test::box(-10, -10, -10, 10, 10, 10), o, "tilted.stl");
  EXPECT_TRUE(f.cut);
  EXPECT_DOUBLE_EQ(f.mesh.V.col(2).minCoeff(), 0.0);
  EXPECT_GT(f.base.area, 100.0);
  EXPECT_GT(enclosed_volume(f.mesh), 0.0);
}

TEST(FieldStage, ScaleAndRotationAreAppliedAndRecorded) {
  field::FieldOptions o;
  o.scale = 2.0;
  o.rotate_deg = {90, 0, 0};  // the box's y extent becomes its height
  o.remesh = field::RemeshMode::Never;
  const auto f = field::compute_field(test::box(0, 0, 0, 10, 20, 5), o, "box");
  EXPECT_NEAR(f.mesh.V.col(2).maxCoeff(), 40.0, 1e-9);
  EXPECT_NEAR(enclosed_volume(f.mesh), 1000.0 * 8, 1e-6);
  EXPECT_NEAR(f.transform(0, 0), 2.0, 1e-12);
}

TEST(FieldStage, PartLargerThanTheBuildVolumeIsRefused) {
  field::FieldOptions o;
  o.build_volume_mm = {100, 100, 100};
  EXPECT_THROW((void)field::compute_field(test::box(0, 0, 0, 10, 10, 150), o, "tall"), InputError);
}

TEST(FieldStage, ArtefactRoundTripsAndConformsToItsSchema) {
  field::FieldOptions o;
  const auto f = field::compute_field(test::cylinder(8, 12, 48, 12), o, "cyl");
  const auto path = test::temp_dir("fieldio") / "field.h5";
  field::write_field(path, f, "cyl.stl", {"field", "i", "p", ""});
  EXPECT_NO_THROW(h5::Reader(path).validate("field"));
  const auto g = field::read_field(path);
  EXPECT_EQ(g.mesh.V, f.mesh.V);
  EXPECT_EQ(g.mesh.F, f.mesh.F);
  EXPECT_EQ(g.delta, f.delta);
  EXPECT_EQ(g.base.l0.data, f.base.l0.data);
  EXPECT_EQ(g.base.face_is_base, f.base.face_is_base);
  EXPECT_EQ(g.delta_max, f.delta_max);
}

// Every test part (tests/data/parts) gets a field: one body, a base, finite δ* >= 0.
class FieldOnModels : public ::testing::TestWithParam<const char*> {};
TEST_P(FieldOnModels, ComputesAValidField) {
  const auto loaded = read_solid(test::model(GetParam()));
  field::FieldOptions o;
  const auto f = field::compute_field(loaded.mesh, o, GetParam());
  EXPECT_GE(f.base.l0.count(), 1u);
  EXPECT_TRUE(f.delta.allFinite());
  EXPECT_GT(f.delta.minCoeff(), -1e-6);
  EXPECT_GT(f.delta_max, f.mesh.V.col(2).maxCoeff() * 0.99) << "δ* runs along the surface: at least the height";
}
INSTANTIATE_TEST_SUITE_P(Models, FieldOnModels,
                         ::testing::Values("branches.stl", "standing_ring.stl", "four_legs.stl", "merging_branches.stl", "arch_two_feet.stl",
                                           "block_boss.stl", "finned_plate.stl", "standing_perforated_plate.stl"),
                         [](const auto& info) {
                           std::string n = info.param;
                           return n.substr(0, n.find('.'));
                         });

// A part in the wrong unit (issue 17): the demo part drawn in metres or in inches, and a 2 m
// part, are refused with one line giving its size and the scale that makes it printable; with
// that scale (recorded in field.h5's parameters) it is accepted, and field.check_size=false
// takes it as it is.
TEST(FieldStage, APartInTheWrongUnitIsRefusedWithTheScaleThatFixesIt) {
  const auto dir = test::temp_dir("units");
  const TriangleMesh demo = read_solid(std::string(ISOLAYER_SOURCE_DIR) + "/data/demo/mushroom.stl").mesh;
  struct Case {
    std::string name;
    TriangleMesh mesh;
    std::string problem, hint, scale;
    std::vector<std::string> extra;  // the 2 m box is 12 faces: remeshing it at 1 mm is not the point
  };
  TriangleMesh metres = demo, inches = demo;
  metres.V *= 0.001;
  inches.V /= 25.4;
  const std::vector<Case> cases = {
      {"metres.stl", metres, "lower than one layer (process.tau_min_mm = 0.3 mm)", "drawn in metres? --set field.scale=1000 makes it ", "1000", {}},
      {"inches.stl", inches, "its base narrower than two beads (2 process.step_over_mm = 2 mm)",
       "drawn in inches? --set field.scale=25.4 makes it ", "25.4", {}},
      {"two_metres.stl", test::box(0, 0, 0, 2000, 500, 300), "larger than the build volume 400 x 400 x 400 mm (field.build_volume_mm)",
       "to print it smaller, --set field.scale=0.2 makes it 400 x 100 x 60 mm", "0.2", {"--set", "field.remesh=never"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const auto mesh = dir / c.name;
    write_mesh(mesh, c.mesh);
    const auto out = dir / (c.name + ".out");
    std::filesystem::create_directory(out);
    std::vector<std::string> args = {mesh.string(), "-o", (out / "field.h5").string()};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const auto refused = test::run_program("isolayer-field", args);
    EXPECT_EQ(refused.status, 2) << refused.err;
    EXPECT_EQ(refused.err.rfind("isolayer-field: " + mesh.string() + ": the part is ", 0), 0u) << refused.err;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
    for (const auto& part : {c.problem, c.hint, std::string("(field.check_size=false plans it as it is)")})
      EXPECT_NE(refused.err.find(part), std::string::npos) << "expected \"" << part << "\" in " << refused.err;
    EXPECT_TRUE(test::files_in(out).empty());

    auto scaled = args;
    scaled.insert(scaled.end(), {"--set", "field.scale=" + c.scale});
    const auto accepted = test::run_program("isolayer-field", scaled);
    ASSERT_EQ(accepted.status, 0) << accepted.err;
    const h5::Reader field(out / "field.h5");
    const std::string params = field.provenance().params;
    const auto at = params.find("field.scale = ");
    ASSERT_NE(at, std::string::npos) << params;
    EXPECT_DOUBLE_EQ(std::stod(params.substr(at + 14)), std::stod(c.scale)) << params;
    const auto V = field.read_matrix<double>("mesh/vertices");
    const double factor = std::stod(c.scale);
    EXPECT_NEAR(V.col(2).maxCoeff() - V.col(2).minCoeff(), factor * (c.mesh.V.col(2).maxCoeff() - c.mesh.V.col(2).minCoeff()), 1e-6);

    auto as_is = args;
    as_is.insert(as_is.end(), {"--set", "field.check_size=false", "--set", "field.remesh=never"});
    std::filesystem::remove(out / "field.h5");
    const auto taken = test::run_program("isolayer-field", as_is);
    EXPECT_EQ(taken.status, 0) << taken.err;
  }
}
