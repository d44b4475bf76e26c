// The fill and harmonic stages: planar layers stay planar, cylinder layers are flat disks,
// tubes give annuli, a cup's cap is clipped to the part, and the meshes are of quality.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "embedded.h"
#include "clip_to_solid.h"
#include "contours.h"
#include "field.h"
#include "fill.h"
#include "fill_io.h"
#include "h5file.h"
#include "harmonic.h"
#include "harmonic_io.h"
#include "mesh_geometry.h"
#include "shapes.h"

using namespace isolayer;

namespace {

struct Part {
  field::FieldResult field;
  std::vector<contours::Level> levels;
};

std::unique_ptr<Part> part_of(const TriangleMesh& m) {
  auto p = std::make_unique<Part>();
  field::FieldOptions o;
  o.remesh = field::RemeshMode::Never;
  p->field = field::compute_field(m, o, "test");
  const contours::FieldSurface s(p->field.mesh, p->field.delta, p->field.normals);
  contours::ContoursOptions co;
  co.choice.target_thickness = 0.5;
  p->levels = contours::compute_levels(s, contours::base_layer(p->field.mesh, p->field.base.l0.data), co);
  return p;
}

std::vector<Points3> loops_of(const contours::Level& l, const contours::LayerPatch& patch) {
  std::vector<Points3> loops;
  for (int i : patch.loops) loops.push_back(l.contour.loops[static_cast<std::size_t>(i)].points);
  return loops;
}

TriangleMesh layer_of(const fill::FilledPatch& f) { return harmonic::harmonic_layer(f.planar, f.position, f.on_boundary); }

double planar_area(const fill::PlanarMesh& m) {
  double a = 0;
  for (Eigen::Index f = 0; f < m.triangles.rows(); ++f) {
    const Eigen::Vector2d p = m.vertices.row(m.triangles(f, 0)), q = m.vertices.row(m.triangles(f, 1)),
                          r = m.vertices.row(m.triangles(f, 2));
    a += 0.5 * ((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x());
  }
  return a;
}

double polygon_area(const fill::PolygonWithHoles& poly) {
  double a = 0;
  for (const auto& l : poly.loops)
    for (Eigen::Index i = 0, n = l.rows(); i < n; ++i) a += 0.5 * (l(i, 0) * l((i + 1) % n, 1) - l((i + 1) % n, 0) * l(i, 1));
  return a;
}

// Smallest angle of each triangle (degrees); no triangle may be inverted or degenerate.
std::vector<double> min_angles(const fill::PlanarMesh& m) {
  std::vector<double> out;
  for (Eigen::Index f = 0; f < m.triangles.rows(); ++f) {
    double lo = 180;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d a = m.vertices.row(m.triangles(f, (k + 1) % 3)) - m.vertices.row(m.triangles(f, k));
      const Eigen::Vector2d b = m.vertices.row(m.triangles(f, (k + 2) % 3)) - m.vertices.row(m.triangles(f, k));
      const double cross = a.x() * b.y() - a.y() * b.x();
      EXPECT_GT(cross, 1e-12) << "inverted or degenerate triangle " << f;
      lo = std::min(lo, std::atan2(cross, a.dot(b)) * 180 / M_PI);
    }
    out.push_back(lo);
  }
  return out;
}

double fraction_at_least(const std::vector<double>& angles, double deg) {
  return static_cast<double>(std::count_if(angles.begin(), angles.end(), [&](double a) { return a >= deg; })) /
         static_cast<double>(angles.size());
}

}  // namespace

TEST(Layers, CylinderLayersAreFlatDisksAtTheirLevel) {
  const auto p = part_of(test::cylinder(10, 20, 96, 40));
  int checked = 0;
  for (const auto& l : p->levels) {
    if (l.delta >= 19.9) continue;
    const auto f = fill::fill_patch(loops_of(l, l.patches.front()), l.patches.front().frame.dp, {});
    const TriangleMesh layer = layer_of(f);
    EXPECT_LT((layer.V.col(2).array() - l.delta).abs().maxCoeff(), 1e-9 * 20) << "planar contour, planar layer";
    EXPECT_NEAR(face_areas(layer).sum(), M_PI * 100, 0.01 * M_PI * 100);
    EXPECT_EQ(f.flattening, fill::Flattening::Projection);
    ++checked;
  }
  EXPECT_GT(checked, 30);
}

TEST(Layers, TriangulationQualityAndAreaOnAHemisphere) {
  const auto p = part_of(test::hemisphere(15, 96, 48));
  for (auto method : {fill::TriangulationMethod::DelaunayRefinement, fill::TriangulationMethod::AdvancingFront}) {
    std::vector<double> all;
    for (const auto& l : p->levels) {
      fill::FillOptions o;
      o.method = method;
      const auto f = fill::fill_patch(loops_of(l, l.patches.front()), l.patches.front().frame.dp, o);
      // Area of the planar mesh equals the polygon's (the polygon of the resampled loop,
      // plus what boundary refinement added on its chords: none of the area changes).
      fill::PolygonWithHoles poly;
      fill::Points2 outer(0, 2);
      for (Eigen::Index v = 0; v < f.planar.vertices.rows(); ++v)
        if (f.planar.boundary_source[static_cast<std::size_t>(v)].loop == 0 && f.planar.boundary_source[static_cast<std::size_t>(v)].t == 0) {
          outer.conservativeResize(outer.rows() + 1, 2);
          outer.row(outer.rows() - 1) = f.planar.vertices.row(v);
        }
      poly.loops.push_back(outer);
      EXPECT_NEAR(planar_area(f.planar), polygon_area(poly), 1e-9 * std::max(1.0, polygon_area(poly)));
      const auto angles = min_angles(f.planar);
      all.insert(all.end(), angles.begin(), angles.end());
      // The layer lies on or under the dome: inside the part.
      const TriangleMesh layer = layer_of(f);
      for (Eigen::Index v = 0; v < layer.V.rows(); ++v) EXPECT_LT(layer.V.row(v).norm(), 15.0 + 1e-6);
    }
    const double q = fraction_at_least(all, 20.0);
    std::cout << (method == fill::TriangulationMethod::AdvancingFront ? "advancing front" : "delaunay") << ": "
              << all.size() << " triangles, " << 100 * q << "% with min angle >= 20 deg\n";
    EXPECT_GE(q, method == fill::TriangulationMethod::DelaunayRefinement ? 0.99 : 0.95);
  }
}

TEST(Layers, TubeLayersAreAnnuli) {
  const auto p = part_of(test::tube(6, 10, 20, 96, 40));
  int checked = 0;
  for (const auto& l : p->levels) {
    if (l.delta > 19) continue;
    ASSERT_EQ(l.patches.size(), 1u);
    const auto f = fill::fill_patch(loops_of(l, l.patches.front()), l.patches.front().frame.dp, {});
    const TriangleMesh layer = layer_of(f);
    EXPECT_NEAR(face_areas(layer).sum(), M_PI * (100 - 36), 0.01 * M_PI * 64);
    // An annulus: V - E + F = 0.
    const long V = layer.V.rows(), F = layer.F.rows();
    long boundary_edges = 0;
    for (bool b : f.on_boundary) boundary_edges += b;
    const long E = (3 * F + boundary_edges) / 2;
    EXPECT_EQ(V - E + F, 0);
    ++checked;
  }
  EXPECT_GT(checked, 30);
}

TEST(Layers, ACupsCapLeavesThePartAndIsClipped) {
  // A cup: outer wall r = 10 up to z = 20, rim down to an inner wall r = 8 and a floor at
  // z = 4. Low contours run round the outer wall only; their harmonic caps span the hollow.
  const TriangleMesh cup = test::revolve({{0, 0}, {10, 0}, {10, 20}, {8, 20}, {8, 4}, {0, 4}}, 96);
  const auto p = part_of(cup);
  const harmonic::SolidClipper solid(p->field.mesh);
  int clipped = 0;
  for (const auto& l : p->levels) {
    const double z = l.contour.loops.front().points.col(2).mean();
    // Levels on the outer wall (δ below its top, 20); past the rim the contours run down the
    // inner wall and their caps lie wholly in the hollow.
    if (z < 6 || l.delta > 19.5 || l.patches.size() != 1 || l.patches.front().loops.size() != 1) continue;
    const auto f = fill::fill_patch(loops_of(l, l.patches.front()), l.patches.front().frame.dp, {});
    const TriangleMesh layer = layer_of(f);
    if (solid.outside_vertices(layer, f.on_boundary, 0.1) == 0) continue;
    const TriangleMesh inside = solid.clipped(layer, 0.1);
    ++clipped;
    // What is left is the ring of the wall, cut along the layer's edges (1 mm): nothing
    // across the hollow (r < 8), and about the annulus's area.
    for (Eigen::Index v = 0; v < inside.V.rows(); ++v) EXPECT_GT(std::hypot(inside.V(v, 0), inside.V(v, 1)), 8.0 - 1.0);
    EXPECT_EQ(solid.outside_vertices(inside, std::vector<bool>(static_cast<std::size_t>(inside.V.rows()), false), 0.1), 0u);
    EXPECT_NEAR(face_areas(inside).sum(), M_PI * (100 - 64), 0.25 * M_PI * 36);
  }
  EXPECT_GT(clipped, 5);
}

TEST(Layers, ArtefactsRoundTripAndConformToTheirSchemas) {
  const auto p = part_of(test::tube(6, 10, 8, 48, 16));
  std::vector<fill::FilledLevelPatch> filled;
  std::vector<harmonic::Layer> layers;
  for (std::size_t k = 0; k < p->levels.size(); ++k)
    for (const auto& patch : p->levels[k].patches) {
      filled.push_back({static_cast<int>(k), p->levels[k].delta, fill::fill_patch(loops_of(p->levels[k], patch), patch.frame.dp, {})});
      layers.push_back({static_cast<int>(k), p->levels[k].delta, patch.frame.dp, layer_of(filled.back().patch), false, 0});
    }
  const auto dir = test::temp_dir("layers");
  fill::write_fill(dir / "fill.h5", filled, {"fill", "i", "p", ""});
  harmonic::write_layers(dir / "layers.h5", layers, {"harmonic", "i", "p", ""});
  EXPECT_NO_THROW(h5::Reader(dir / "fill.h5").validate("fill"));
  EXPECT_NO_THROW(h5::Reader(dir / "layers.h5").validate("layers"));
  const auto f2 = fill::read_fill(dir / "fill.h5");
  const auto l2 = harmonic::read_layers(dir / "layers.h5");
  ASSERT_EQ(f2.size(), filled.size());
  ASSERT_EQ(l2.size(), layers.size());
  for (std::size_t i = 0; i < filled.size(); ++i) {
    EXPECT_EQ(f2[i].patch.planar.vertices, filled[i].patch.planar.vertices);
    EXPECT_EQ(f2[i].patch.planar.triangles, filled[i].patch.planar.triangles);
    EXPECT_EQ(f2[i].patch.position, filled[i].patch.position);
    EXPECT_EQ(f2[i].patch.on_boundary, filled[i].patch.on_boundary);
    EXPECT_EQ(l2[i].mesh.V, layers[i].mesh.V);
    EXPECT_EQ(l2[i].mesh.F, layers[i].mesh.F);
    EXPECT_EQ(l2[i].delta, layers[i].delta);
  }
}

// Every test part (tests/data/parts) through field, contours, fill and harmonic: no failure,
// and the counts of non-simple projections and clipped layers on record.
class CurvedLayersOnModels : public ::testing::TestWithParam<const char*> {};
TEST_P(CurvedLayersOnModels, AllLevelsAreProcessed) {
  // The pipeline up to the harmonic stage (the slice stage has its own tests).
  const auto dir = test::temp_dir("model");
  std::string pipeline(embedded::text("default.toml"));
  const auto slice_line = pipeline.find("  { name = \"slice\"");
  ASSERT_NE(slice_line, std::string::npos);
  pipeline.erase(slice_line, pipeline.find("\n]", slice_line) + 1 - slice_line);  // slice and every stage after it
  pipeline.erase(pipeline.find("[slice]"));
  test::write_text(dir / "layers.toml", pipeline);
  const auto out = dir / "out";
  const auto r = test::run_program("isolayer", {"run", test::model(GetParam()).string(), "-o", out.string(), "-q", "-c",
                                                (dir / "layers.toml").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(test::read_text(out / "report.json"));
  EXPECT_EQ(report["fill"]["patches"], report["contours"]["patches"]);
  EXPECT_EQ(report["harmonic"]["layers"], report["contours"]["patches"]);
  EXPECT_GE(report["fill"]["fraction_min_angle_20"].get<double>(), 0.99);
  std::cout << GetParam() << ": " << report["contours"]["levels"] << " levels, " << report["contours"]["patches"]
            << " patches, " << report["fill"]["non_simple_projections"] << " non-simple projections, "
            << report["harmonic"]["clipped_layers"] << " clipped layers\n";
}
INSTANTIATE_TEST_SUITE_P(Models, CurvedLayersOnModels,
                         ::testing::Values("branches.stl", "standing_ring.stl", "four_legs.stl", "merging_branches.stl", "arch_two_feet.stl",
                                           "block_boss.stl", "finned_plate.stl", "standing_perforated_plate.stl"),
                         [](const auto& info) {
                           std::string n = info.param;
                           return n.substr(0, n.find('.'));
                         });
