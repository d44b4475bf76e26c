// isolayer-bench-kernels: Google Benchmark micro-benchmarks of the hot kernels.
//   geodesic solve      heat_geodesics on bunny.obj (ISOLAYER_MODELS_DIR) from its lowest vertices
//   thickness queries   PrintedPart::exact_distance 0.3-1.5 mm above a rippled layer of radius 30 mm
//                       with 1 mm and 0.25 mm edges (voxel 0.6 mm, band 2 mm), per query
//   printed part add    PrintedPart::add_surface of a second 9,800-triangle layer 0.3 mm over the
//                       first (60 x 60 mm; voxel 0.15 mm, band 2 mm), with the grid and without
//   advancing front     fill::advancing_front of a disk of radius 10 with 100 boundary points
//                       (target edge = their spacing), front and Delaunay flips
//   harmonic solve      harmonic_layer of a 4,800-vertex planar disk onto a saddle contour
//   ring extraction     path::rings of a 4,800-vertex layer disk (19 rings at s_d = 1 mm)
// Run: build/bin/isolayer-bench-kernels [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "advancing_front.h"
#include "harmonic.h"
#include "heat_geodesics.h"
#include "mesh_geometry.h"
#include "mesh_io.h"
#include "printed_part.h"
#include "rings.h"
#include "shapes.h"
#include <cstdlib>

using namespace isolayer;

namespace {

const TriangleMesh& bunny() {
  static const TriangleMesh m = [] {
    const char* dir = std::getenv("ISOLAYER_MODELS");
    const auto path = std::filesystem::path(dir ? dir : ISOLAYER_BENCH_MODELS_DIR) / "bunny.obj";
    return read_solid(path).mesh;
  }();
  return m;
}

void geodesic_solve(benchmark::State& state) {
  const TriangleMesh& m = bunny();
  const double z0 = m.V.col(2).minCoeff();
  std::vector<int> sources;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    if (m.V(v, 2) < z0 + 0.5) sources.push_back(static_cast<int>(v));
  for (auto _ : state) benchmark::DoNotOptimize(heat_geodesics(m, sources));
  state.counters["faces"] = double(m.F.rows());
}

void thickness_queries(benchmark::State& state) {
  TriangleMesh layer = test::disk(30, static_cast<int>(state.range(0)));
  for (Eigen::Index v = 0; v < layer.V.rows(); ++v)
    layer.V(v, 2) = 0.8 * std::sin(layer.V(v, 0) / 3) * std::cos(layer.V(v, 1) / 4);
  // range(1): 1 = the OpenVDB grid's closest-triangle indices, 0 = the surface trees alone
  // (the slice stage's default); both exact.
  part::PrintedPart part({0.6, 2.0, state.range(1) != 0});
  part.add_surface(layer, face_normals(layer));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> xy(-25, 25), h(0.3, 1.5);
  std::vector<Eigen::Vector3d> points(4096);
  for (auto& p : points) {
    p = Eigen::Vector3d(xy(rng), xy(rng), 0);
    p.z() = 0.8 * std::sin(p.x() / 3) * std::cos(p.y() / 4) + h(rng);
  }
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(part.exact_distance(points[i++ % points.size()]));
  state.SetItemsProcessed(state.iterations());
  state.counters["triangles"] = double(layer.F.rows());
}

// The former PrintedPart.Benchmark test's layers: 70 x 70 cells over 60 x 60 mm, rippled.
TriangleMesh rippled_square(double dz) {
  return test::height_field(0, 60, 0, 60, 70, 70, [dz](double x, double y) { return dz + 1.5 * std::sin(x / 7) * std::cos(y / 9); });
}

void printed_part_add(benchmark::State& state) {
  const TriangleMesh first = rippled_square(0), second = rippled_square(0.3);
  const Points3 up0 = face_normals(first), up1 = face_normals(second);
  for (auto _ : state) {
    state.PauseTiming();
    part::PrintedPart part({0.15, 2.0, state.range(0) != 0});
    part.add_surface(first, up0);
    state.ResumeTiming();
    part.add_surface(second, up1);
    benchmark::DoNotOptimize(part.triangle_count());
  }
  state.counters["triangles"] = double(second.F.rows());
}

void advancing_front_disk(benchmark::State& state) {
  const int n = 100;
  fill::PolygonWithHoles disk;
  disk.loops.emplace_back(n, 2);
  for (int i = 0; i < n; ++i) disk.loops[0].row(i) << 10 * std::cos(2 * std::numbers::pi * i / n), 10 * std::sin(2 * std::numbers::pi * i / n);
  fill::AdvancingFrontOptions o;
  o.target_edge = 2 * 10 * std::sin(std::numbers::pi / n);
  std::size_t triangles = 0;
  for (auto _ : state) triangles = std::size_t(fill::advancing_front(disk, o).triangles.rows());
  state.counters["triangles"] = double(triangles);
}

void harmonic_solve(benchmark::State& state) {
  const TriangleMesh disk = test::disk(20, 40);
  fill::PlanarMesh planar;
  planar.vertices = disk.V.leftCols(2);
  planar.triangles = disk.F;
  const Loops border = boundary_loops(disk, std::vector<bool>(std::size_t(disk.F.rows()), true));
  std::vector<bool> on_boundary(std::size_t(disk.V.rows()), false);
  for (auto v : border.data) on_boundary[std::size_t(v)] = true;
  Points3 position = disk.V;
  for (Eigen::Index v = 0; v < disk.V.rows(); ++v) position(v, 2) = 0.02 * (disk.V(v, 0) * disk.V(v, 0) - disk.V(v, 1) * disk.V(v, 1));
  for (auto _ : state) benchmark::DoNotOptimize(harmonic::harmonic_layer(planar, position, on_boundary));
  state.counters["vertices"] = double(disk.V.rows());
}

void ring_extraction(benchmark::State& state) {
  const TriangleMesh disk = test::disk(20, 40);
  Eigen::VectorXd distance(disk.V.rows());
  for (Eigen::Index v = 0; v < disk.V.rows(); ++v) distance(v) = 20 - disk.V.row(v).head<2>().norm();
  const Points3 carried = Points3::Zero(disk.V.rows(), 3);
  for (auto _ : state) benchmark::DoNotOptimize(path::rings(disk, distance, carried, {}));
  state.counters["vertices"] = double(disk.V.rows());
}

}  // namespace

BENCHMARK(geodesic_solve)->Unit(benchmark::kMillisecond);
BENCHMARK(thickness_queries)->ArgsProduct({{30, 120}, {1, 0}})->ArgNames({"rings", "grid"})->Unit(benchmark::kMicrosecond);
BENCHMARK(printed_part_add)->Arg(1)->Arg(0)->ArgName("grid")->Unit(benchmark::kMillisecond);
BENCHMARK(advancing_front_disk)->Unit(benchmark::kMillisecond);
BENCHMARK(harmonic_solve)->Unit(benchmark::kMillisecond);
BENCHMARK(ring_extraction)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
