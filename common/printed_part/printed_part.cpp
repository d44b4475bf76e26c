// The printed part as an incrementally grown narrow-band distance grid (Section 2.3).
//
// Data kept:
//  - every triangle ever added (three corners, in mm) and its growth normal, in one global
//    list; a triangle's global index is its position in that list;
//  - per surface, which triangles share each vertex (for the local refinement below);
//  - `dist`: an openvdb::FloatGrid of the unsigned distance (mm) from each voxel centre to
//    the nearest printed triangle, active in a narrow band of `band_voxels` voxels;
//  - `index`: an openvdb::Int32Grid, same topology, with the global index of that triangle.
//
// add_surface() voxelizes only the new surface (openvdb::tools::meshToVolume, unsigned, with
// its closest-polygon grid) and merges it voxel by voxel into the accumulated grids: the
// smaller distance wins, a tie goes to the smaller triangle index. Nothing is ever rebuilt.
//
// exact_distance(p):
//  1. gathers the closest-triangle indices of the voxel containing p and its 26 neighbours
//     and evaluates the exact point-triangle distance to each (Ericson, Real-Time Collision
//     Detection, 5.1.5);
//  2. refines locally: from each candidate it moves to the closest of the triangles that
//     share a vertex with the current one, while that is strictly closer (a descent over
//     the surface's vertex adjacency); the answer is the closest triangle evaluated, ties
//     going to the smaller index; its growth normal gives the sign.
// Step 1 alone is what the grid offers: each of the 27 voxel centres c stores the triangle
// closest to c, and the triangle T closest to p is found whenever T is also closest to one
// of these centres. That fails where T's Voronoi region is too thin to hold any of the 27
// centres: triangles much smaller than a voxel, typically fans of slivers around a pole or
// a cone apex (the test's spherical cap: errors up to 0.05 mm with 0.15 mm voxels).
// Step 2 repairs these cases: a descent stops only at a triangle whose closest point is a
// local minimum of the distance from p over the surface, and that is the global minimum
// whenever p is nearer to the surface than the surface's local feature size (radius of
// curvature, half the distance to another sheet), or when any candidate lies in the right
// basin. What can still be missed:
//  - the true closest triangle when p is farther than the local radius of curvature of a
//    rippled surface and no candidate lies in its basin (descending from the best candidate
//    only missed 12 of the 20000 points of the test DenseRippledSurfaceMatchesBruteForce,
//    by up to 0.0016 mm; descending from every candidate, as done, misses none there);
//  - a surface none of whose triangles is closest to any of the 27 centres (several
//    surfaces almost equidistant from p within a voxel);
//  - anything step 2 needs adjacency for, on meshes whose triangles do not share vertex
//    indices (unwelded): step 1 only.
// The error is never negative (the answer is the distance to a real triangle) and is at
// most 2|p - c0| <= sqrt(3) voxels, c0 the centre of p's voxel, wherever the triangle stored
// at c0 is truly the closest to c0. meshToVolume's own index grid is made by propagating
// indices from neighbouring voxels beyond the first one or two voxels from the surface, so
// that holds only approximately far from the surface; step 2 makes up for it.
#include "printed_part.h"

#include "closest_point.h"
#include "surface_trees.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace isolayer::part {

namespace {

using openvdb::Coord;
using openvdb::FloatGrid;
using openvdb::FloatTree;
using openvdb::Int32Grid;
using openvdb::Int32Tree;
using Vec3 = Eigen::Vector3d;

const openvdb::Int32 kNoIndex = openvdb::Int32(openvdb::util::INVALID_IDX);

struct StoredTriangle {
  Vec3 a, b, c;
  Vec3 normal;                          // growth side
  std::array<std::uint32_t, 3> vertex;  // global vertex ids (into vertex_faces_begin)
};

// A triangle evaluated for a query: squared distance, global index, closest point.
struct Hit {
  double d2 = std::numeric_limits<double>::infinity();
  openvdb::Int32 index = std::numeric_limits<openvdb::Int32>::max();
  Vec3 point = Vec3::Zero();
  // The order that decides the answer: distance first, then the smaller index.
  bool better_than(const Hit& o) const { return d2 < o.d2 || (d2 == o.d2 && index < o.index); }
};

// The triangles the descents of one query have walked through. Small: a descent takes a
// few steps; past the capacity nothing is remembered (costs repeated work, not accuracy).
struct Walked {
  std::array<openvdb::Int32, 128> index;
  int size = 0;
  bool contains(openvdb::Int32 t) const {
    return std::find(index.begin(), index.begin() + size, t) != index.begin() + size;
  }
  void add(openvdb::Int32 t) {
    if (size < int(index.size())) index[std::size_t(size++)] = t;
  }
};

// meshToVolume's view of one surface: corners already in index space.
struct SurfaceAdapter {
  const std::vector<openvdb::Vec3d>* points;
  const Faces* faces;
  std::size_t polygonCount() const { return std::size_t(faces->rows()); }
  std::size_t pointCount() const { return points->size(); }
  std::size_t vertexCount(std::size_t) const { return 3; }
  void getIndexSpacePoint(std::size_t n, std::size_t v, openvdb::Vec3d& pos) const {
    pos = (*points)[std::size_t((*faces)(Eigen::Index(n), Eigen::Index(v)))];
  }
};

void initialize_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

}  // namespace

struct PrintedPart::Impl {
  PrintedPartOptions options;
  int band_voxels = 0;
  float background = 0;  // band_voxels * voxel_size: meshToVolume's exterior background
  openvdb::math::Transform::Ptr transform;
  FloatGrid::Ptr dist;
  Int32Grid::Ptr index;
  std::vector<StoredTriangle> triangles;
  SurfaceTrees far;  // the same triangles, for queries outside the band
  // Vertex -> triangles of its surface, as one CSR over all surfaces' vertices.
  std::vector<std::size_t> vertex_faces_begin{0};
  std::vector<openvdb::Int32> vertex_faces;

  Hit evaluate(const Vec3& p, openvdb::Int32 t) const;
  Hit descend(const Vec3& p, Hit from, Walked& walked) const;
  Thickness exact(const Vec3& p) const;
  Thickness beyond(const Vec3& p) const;
  Thickness signed_answer(const Vec3& p, double d2, std::int64_t index, const Vec3& point,
                          bool beyond_band) const;
  void merge(const FloatTree& new_dist, const Int32Tree& new_index);
  struct Band {
    FloatGrid::Ptr dist;
    Int32Grid::Ptr index;
  };
  Band surface_band(const TriangleMesh& surface, std::size_t offset) const;
};

PrintedPart::PrintedPart(const PrintedPartOptions& options) : impl_(std::make_unique<Impl>()) {
  if (!(options.voxel_size > 0) || !std::isfinite(options.voxel_size))
    throw std::invalid_argument("PrintedPart: voxel_size must be positive, got " +
                                std::to_string(options.voxel_size));
  if (!(options.band > 0) || !std::isfinite(options.band))
    throw std::invalid_argument("PrintedPart: band must be positive, got " +
                                std::to_string(options.band));
  initialize_openvdb();
  Impl& m = *impl_;
  m.options = options;
  // The small tolerance keeps e.g. band = 2.0, voxel = 0.1 at 20 voxels, not 21.
  m.band_voxels = std::max(1, int(std::ceil(options.band / options.voxel_size - 1e-9)));
  m.background = float(m.band_voxels * options.voxel_size);
  m.transform = openvdb::math::Transform::createLinearTransform(options.voxel_size);
  m.dist = FloatGrid::create(m.background);
  m.dist->setTransform(m.transform->copy());
  m.dist->setGridClass(openvdb::GRID_UNKNOWN);
  m.index = Int32Grid::create(kNoIndex);
  m.index->setTransform(m.transform->copy());
}

PrintedPart::~PrintedPart() = default;

void PrintedPart::add_surface(const TriangleMesh& surface, const Points3& growth_normals) {
  Impl& m = *impl_;
  const Eigen::Index nf = surface.F.rows(), nv = surface.V.rows();
  if (growth_normals.rows() != nf)
    throw std::invalid_argument("PrintedPart::add_surface: " + std::to_string(nf) +
                                " faces but " + std::to_string(growth_normals.rows()) +
                                " growth normals");
  if (nf == 0) return;
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      if (surface.F(f, k) < 0 || surface.F(f, k) >= nv)
        throw std::invalid_argument("PrintedPart::add_surface: face " + std::to_string(f) +
                                    " refers to vertex " + std::to_string(surface.F(f, k)) +
                                    " of " + std::to_string(nv));
  if (!surface.V.allFinite() || !growth_normals.allFinite())
    throw std::invalid_argument("PrintedPart::add_surface: non-finite vertex or normal");
  const std::size_t offset = m.triangles.size();
  const std::size_t vertex_offset = m.vertex_faces_begin.size() - 1;
  if (offset + std::size_t(nf) >= std::size_t(std::numeric_limits<openvdb::Int32>::max()) ||
      vertex_offset + std::size_t(nv) >= std::size_t(std::numeric_limits<std::uint32_t>::max()))
    throw std::length_error("PrintedPart::add_surface: too many triangles or vertices");

  // This surface's own narrow band, in the same index space. Computed before anything is
  // stored, so that a failure here leaves the part as it was.
  std::optional<Impl::Band> band;
  if (m.options.use_grid) band = m.surface_band(surface, offset);

  // Store the triangles with their global indices offset..offset+nf-1 (no exact reserve:
  // that would reallocate and copy every stored triangle on each call).
  for (Eigen::Index f = 0; f < nf; ++f) {
    StoredTriangle t;
    t.a = surface.V.row(surface.F(f, 0)).transpose();
    t.b = surface.V.row(surface.F(f, 1)).transpose();
    t.c = surface.V.row(surface.F(f, 2)).transpose();
    t.normal = growth_normals.row(f).transpose();
    for (int k = 0; k < 3; ++k)
      t.vertex[std::size_t(k)] = std::uint32_t(vertex_offset + std::size_t(surface.F(f, k)));
    m.triangles.push_back(t);
  }
  // Vertex -> faces for this surface's vertices, appended to the CSR.
  {
    std::vector<std::size_t> count(std::size_t(nv) + 1, 0);
    for (Eigen::Index f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) ++count[std::size_t(surface.F(f, k)) + 1];
    const std::size_t base = m.vertex_faces.size();
    for (Eigen::Index v = 0; v < nv; ++v) count[std::size_t(v) + 1] += count[std::size_t(v)];
    m.vertex_faces.resize(m.vertex_faces.size() + 3 * std::size_t(nf));
    std::vector<std::size_t> fill(count.begin(), count.end() - 1);
    for (Eigen::Index f = 0; f < nf; ++f)  // ascending face order within each vertex
      for (int k = 0; k < 3; ++k)
        m.vertex_faces[base + fill[std::size_t(surface.F(f, k))]++] =
            openvdb::Int32(offset + std::size_t(f));
    for (Eigen::Index v = 0; v < nv; ++v)
      m.vertex_faces_begin.push_back(base + count[std::size_t(v) + 1]);
  }

  if (band) m.merge(band->dist->tree(), band->index->tree());
  m.far.add(surface, std::int64_t(offset));
}

// The narrow band of one surface (meshToVolume's unsigned distances and closest-polygon
// indices), with the indices shifted to global triangle indices from `offset`.
PrintedPart::Impl::Band PrintedPart::Impl::surface_band(const TriangleMesh& surface, std::size_t offset) const {
  const Eigen::Index nv = surface.V.rows();
  std::vector<openvdb::Vec3d> points(static_cast<std::size_t>(nv));
  for (Eigen::Index v = 0; v < nv; ++v)
    points[std::size_t(v)] = transform->worldToIndex(
        openvdb::Vec3d(surface.V(v, 0), surface.V(v, 1), surface.V(v, 2)));
  const SurfaceAdapter adapter{&points, &surface.F};
  Band b;
  b.index = Int32Grid::create(kNoIndex);
  Int32Grid& new_index = *b.index;
  b.dist = openvdb::tools::meshToVolume<FloatGrid>(
      adapter, *transform, float(band_voxels), float(band_voxels),
      openvdb::tools::UNSIGNED_DISTANCE_FIELD, &new_index);
  b.dist->tree().voxelizeActiveTiles();

  // Local polygon indices -> global triangle indices.
  {
    std::vector<Int32Tree::LeafNodeType*> leaves;
    leaves.reserve(new_index.tree().leafCount());
    new_index.tree().getNodes(leaves);
    const auto shift = openvdb::Int32(offset);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size()),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          openvdb::Int32* data = leaves[i]->buffer().data();
                          for (openvdb::Index o = 0; o < Int32Tree::LeafNodeType::SIZE; ++o)
                            if (data[o] != kNoIndex) data[o] += shift;
                        }
                      });
  }
  return b;
}

// Voxel-wise minimum of (distance, index) pairs. Each leaf of the new tree is merged into
// its own leaf of the accumulated trees, so the leaves are independent and the parallel
// loop gives the same result for any thread count or schedule.
void PrintedPart::Impl::merge(const FloatTree& new_dist, const Int32Tree& new_index) {
  using DistLeaf = FloatTree::LeafNodeType;
  using IndexLeaf = Int32Tree::LeafNodeType;
  struct Job {
    const DistLeaf* src_dist;
    const IndexLeaf* src_index;
    DistLeaf* dst_dist;
    IndexLeaf* dst_index;
  };
  std::vector<Job> jobs;
  jobs.reserve(new_dist.leafCount());
  FloatTree& dist_tree = dist->tree();
  Int32Tree& index_tree = index->tree();
  openvdb::tree::ValueAccessor<FloatTree, false> dist_acc(dist_tree);
  openvdb::tree::ValueAccessor<Int32Tree, false> index_acc(index_tree);
  openvdb::tree::ValueAccessor<const Int32Tree, false> src_index_acc(new_index);
  for (auto it = new_dist.cbeginLeaf(); it; ++it) {
    const DistLeaf& leaf = *it;
    if (leaf.isEmpty()) continue;
    const IndexLeaf* src_index = src_index_acc.probeConstLeaf(leaf.origin());
    if (!src_index) continue;  // cannot happen: meshToVolume keeps both topologies together
    // touchLeaf creates missing leaves filled with the (inactive) background.
    jobs.push_back({&leaf, src_index, dist_acc.touchLeaf(leaf.origin()),
                    index_acc.touchLeaf(leaf.origin())});
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, jobs.size()),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t j = r.begin(); j != r.end(); ++j) {
                        const Job& job = jobs[j];
                        const float* sd = job.src_dist->buffer().data();
                        const openvdb::Int32* si = job.src_index->buffer().data();
                        for (auto v = job.src_dist->cbeginValueOn(); v; ++v) {
                          const openvdb::Index o = v.pos();
                          const openvdb::Int32 ni = si[o];
                          if (ni == kNoIndex) continue;
                          const float nd = sd[o];
                          const bool was_on = job.dst_dist->isValueOn(o);
                          const float od = job.dst_dist->getValue(o);
                          const openvdb::Int32 oi = job.dst_index->getValue(o);
                          if (!was_on || nd < od || (nd == od && ni < oi)) {
                            job.dst_dist->setValueOn(o, nd);
                            job.dst_index->setValueOn(o, ni);
                          }
                        }
                      }
                    });
}

namespace {
// Index-space coordinates that voxel coordinates (Int32) can hold, with room for the
// neighbours; anything else (non-finite, or kilometres away) is beyond every band.
bool addressable(const openvdb::Vec3d& ijk) {
  constexpr double kLimit = 1 << 30;
  return std::abs(ijk[0]) < kLimit && std::abs(ijk[1]) < kLimit && std::abs(ijk[2]) < kLimit;
}
}  // namespace

Thickness PrintedPart::exact_distance(const Eigen::Vector3d& p) const { return impl_->exact(p); }

// The side is that of the triangle facing p most directly among those at the same distance
// sharing a vertex with the nearest one: where the closest point is an edge or a corner, the
// triangles meeting there may disagree, and "the nearest triangle" alone would make the sign
// depend on which of them a search happened to return (grid and trees would differ).
Thickness PrintedPart::Impl::signed_answer(const Vec3& p, double d2, std::int64_t index,
                                           const Vec3& point, bool beyond_band) const {
  const double d = std::sqrt(d2);
  const StoredTriangle& nearest = triangles[std::size_t(index)];
  double side = (p - point).dot(nearest.normal);
  std::int64_t chosen = index;
  for (const std::uint32_t v : nearest.vertex)
    for (std::size_t k = vertex_faces_begin[v]; k < vertex_faces_begin[v + 1]; ++k) {
      const openvdb::Int32 t = vertex_faces[k];
      if (t == index) continue;
      const Hit h = evaluate(p, t);
      if (!(h.d2 <= d2 * (1 + 1e-12))) continue;
      const double s = (p - h.point).dot(triangles[std::size_t(t)].normal);
      if (std::abs(s) > std::abs(side) * (1 + 1e-12) || (std::abs(s) >= std::abs(side) && t < chosen))
        side = s, chosen = t;
    }
  return {side < 0 ? -d : d, point, beyond_band, true};
}

Thickness PrintedPart::Impl::beyond(const Vec3& p) const {
  if (far.empty()) return {options.band, Vec3::Zero(), true, false};
  const NearestTriangle n = far.nearest(p);
  return signed_answer(p, n.squared_distance, n.index, n.point, true);
}

Thickness PrintedPart::Impl::exact(const Vec3& p) const {
  if (!p.allFinite()) throw std::invalid_argument("PrintedPart::exact_distance: non-finite point");
  const openvdb::Vec3d xyz = transform->worldToIndex(openvdb::Vec3d(p.x(), p.y(), p.z()));
  if (!options.use_grid || !addressable(xyz)) return beyond(p);
  const Coord centre = Coord::round(xyz);

  // The closest-triangle indices of the 3x3x3 voxels around p, without repeats.
  std::array<openvdb::Int32, 27> candidates;
  int count = 0;
  openvdb::tree::ValueAccessor<const Int32Tree, false> acc(index->tree());
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        openvdb::Int32 t = kNoIndex;
        if (!acc.probeValue(centre.offsetBy(dx, dy, dz), t) || t == kNoIndex) continue;
        if (std::find(candidates.begin(), candidates.begin() + count, t) ==
            candidates.begin() + count)
          candidates[std::size_t(count++)] = t;
      }
  if (count == 0) return beyond(p);

  // Step 1: the candidates themselves, in (distance, index) order. Step 2: a descent from
  // each of them, stopping early where it joins a path already walked (the candidates are
  // neighbours, so their descents mostly merge after a step or two). The answer is the
  // minimum of (distance, index) over everything evaluated.
  std::array<Hit, 27> hits;
  Hit best;
  for (int i = 0; i < count; ++i) {
    hits[std::size_t(i)] = evaluate(p, candidates[std::size_t(i)]);
    if (hits[std::size_t(i)].better_than(best)) best = hits[std::size_t(i)];
  }
  std::sort(hits.begin(), hits.begin() + count,
            [](const Hit& x, const Hit& y) { return x.better_than(y); });
  Walked walked;
  for (int i = 0; i < count; ++i) {
    const Hit local = descend(p, hits[std::size_t(i)], walked);
    if (local.better_than(best)) best = local;
  }

  // Beyond the band a triangle outside the 27 voxels' candidates may be closer.
  if (!(std::sqrt(best.d2) <= options.band)) return beyond(p);
  return signed_answer(p, best.d2, best.index, best.point, false);
}

Hit PrintedPart::Impl::evaluate(const Vec3& p, openvdb::Int32 t) const {
  const StoredTriangle& tri = triangles[std::size_t(t)];
  Hit h;
  h.index = t;
  h.point = closest_on_triangle(p, tri.a, tri.b, tri.c);
  h.d2 = (p - h.point).squaredNorm();
  return h;
}

// Moves to the best triangle sharing a vertex with the current one while that is better,
// and returns the last one. Each move strictly decreases (distance, index), so the descent
// ends. A triangle already walked through (by this or an earlier descent of the same query)
// ends the descent: from there on it would repeat a path whose triangles have all been
// evaluated already; what it returns then is no better than what that path found.
Hit PrintedPart::Impl::descend(const Vec3& p, Hit current, Walked& walked) const {
  for (;;) {
    if (walked.contains(current.index)) return current;
    walked.add(current.index);
    Hit next = current;
    for (const std::uint32_t v : triangles[std::size_t(current.index)].vertex)
      for (std::size_t k = vertex_faces_begin[v]; k < vertex_faces_begin[v + 1]; ++k) {
        const openvdb::Int32 t = vertex_faces[k];
        if (t == current.index) continue;
        const Hit h = evaluate(p, t);
        if (h.better_than(next)) next = h;
      }
    if (next.index == current.index) return current;
    current = next;
  }
}

std::size_t PrintedPart::triangle_count() const { return impl_->triangles.size(); }

}  // namespace isolayer::part
