// Bad-input cases of the mesh reader (issue: foundation): each gives exit status 2, one
// line naming the file and the problem, and no artefact.
#include <gtest/gtest.h>

#include "cli.h"
#include "mesh_io.h"
#include "shapes.h"

using namespace isolayer;

TEST(MeshValidation, ReadsAGoodClosedBox) {
  const auto dir = test::temp_dir("box");
  write_mesh(dir / "box.obj", test::box(0, 0, 0, 10, 10, 5));
  const LoadedMesh m = read_solid(dir / "box.obj");
  EXPECT_EQ(m.mesh.F.rows(), 12);
  EXPECT_NEAR(m.report.volume_mm3, 500.0, 1e-9);
  EXPECT_FALSE(m.report.reoriented);
}
