// Flat levels of the volume field (flat_levels.h): the faces the field's fronts reach all at
// once, found with their areas, and the decomposition placing a level on a step's flat top
// instead of just above it, where the level was cut away with the part's outside and the slab
// below the step was never printed (tests/data/parts/block_boss.stl lost 6 % of its volume).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "clip_to_solid.h"
#include "decomposition.h"
#include "field.h"
#include "flat_levels.h"
#include "mesh_geometry.h"
#include "shapes.h"
#include "volume_decomposition.h"

using namespace isolayer;

namespace {

constexpr double pi = std::numbers::pi;

// A disc of radius 8 up to z = step, a column of radius 3 on it up to 10.
TriangleMesh stepped_cylinder(double step) {
  return test::revolve({{0, 0}, {8, 0}, {8, step}, {3, step}, {3, 10}, {0, 10}}, 128);
}

// The area of a regular n-gon of circumradius r: what revolve's rings enclose.
double polygon_area(double r, int n) { return 0.5 * n * r * r * std::sin(2 * pi / n); }

}  // namespace

TEST(FlatLevels, AStepsFacesAreFoundWithTheirAreas) {
  const TriangleMesh m = stepped_cylinder(6.3);
  const std::vector<slice::FlatLevel> f = slice::flat_levels(m, m.V.col(2), {});  // u = z: the field of a part reached straight up
  ASSERT_EQ(f.size(), 3u);
  EXPECT_NEAR(f[0].value, 0, 1e-12);
  EXPECT_NEAR(f[1].value, 6.3, 1e-12);
  EXPECT_NEAR(f[2].value, 10, 1e-12);
  EXPECT_NEAR(f[0].area, polygon_area(8, 128), 1e-9);
  EXPECT_NEAR(f[1].area, polygon_area(8, 128) - polygon_area(3, 128), 1e-9);
  EXPECT_NEAR(f[2].area, polygon_area(3, 128), 1e-9);
}

TEST(FlatLevels, ACurvedCrestIsNotFlat) {
  const TriangleMesh m = test::hemisphere(10, 128, 64);
  const std::vector<slice::FlatLevel> f = slice::flat_levels(m, m.V.col(2), {});
  ASSERT_EQ(f.size(), 1u);  // the base disc only: the faces within 5° of level about the pole make 2.4 mm²
  EXPECT_NEAR(f[0].value, 0, 1e-12);
}

TEST(FlatLevels, StopsKeepTheLargerOfTwoCloseOnesAndNoneByTheEnds) {
  const std::vector<slice::FlatLevel> f{{0.2, 50}, {6.0, 2400}, {6.2, 10}, {12.0, 20}, {12.1, 30}, {25.9, 100}};
  EXPECT_EQ(slice::level_stops(f, 26, 0.3), (std::vector<double>{6.0, 12.1, 26}));
  EXPECT_EQ(slice::level_stops({}, 26, 0.3), (std::vector<double>{26}));
}

TEST(FlatLevels, VolumeLayersEndOnAStepInsteadOfLosingTheSlabBelowIt) {
  const double step = 6.3;  // uniform 0.5 mm levels would lie at 6.0 and 6.5
  const test::VolumeLayers v = test::volume_layers(stepped_cylinder(step));
  const slice::Decomposition& d = v.layers;
  const slice::DecompositionOptions& o = v.options;
  EXPECT_EQ(d.flat_levels, 1u);
  // Straight up the field grows 1 + λ per mm (the rise, volume_field.h): levels are that many
  // times their thickness apart.
  const double per_mm = 1 + o.volume.rise;
  for (const auto& l : d.levels) {
    EXPECT_GE(l.interval / per_mm, o.tau_min);
    EXPECT_LE(l.interval / per_mm, o.tau_max);
  }
  // One level lies on the step, a hair below it, reaching out to the disc's rim.
  bool on_step = false;
  for (const auto& p : d.patches)
    if (std::abs(p.delta / per_mm - step) < 0.05) {
      on_step = true;
      // (the rim 0.1-0.2 mm short: the trilinear signed distance rounds the sharp edge; a level
      // just above the step kept only the column, 28 mm²)
      EXPECT_GT(face_areas(p.mesh).sum(), 0.9 * pi * 64) << "level " << p.delta;
      EXPECT_NEAR(p.mesh.V.col(2).mean(), step, 0.05);
    }
  EXPECT_TRUE(on_step);
}
