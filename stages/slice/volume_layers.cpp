#include "volume_layers.h"

#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "cgal_surface.h"

namespace isolayer::slice {
namespace {

// The six tetrahedra of a cube around its diagonal 0-7 (corner c at offset (c & 1, c >> 1 & 1, c >> 2 & 1)).
constexpr std::array<std::array<int, 4>, 6> kTetrahedra{{{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}}};

// Where a level crosses the edge from value a to value b: kept off the ends by a hair so that
// no two crossings of a cube coincide (degenerate triangles would upset the remesher).
double crossing_parameter(double a, double b, double level) {
  return std::clamp((level - a) / (b - a), 1e-4, 1 - 1e-4);
}

// Where the part's surface crosses the segment p0-p1 whose ends have the signed distances s0
// and s1 (of opposite signs): regula falsi (Illinois) on the trilinear signed distance along
// it, from the linear guess, so that a layer's boundary lies on the surface although the
// segment is longer than a voxel. Iterated until the bracket is 1e-6 mm long (8 fixed
// iterations left the bracket wide where the segment starts on the surface and runs along
// it, by a thin fin's end: the secant of that bracket put the cut 0.4 mm outside the fin),
// and the bracket's inside end is returned, so that the cut never lies outside the part's
// interpolated surface; kept off the ends as crossing_parameter does.
double surface_crossing(const VolumeField& g, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double s0, double s1) {
  // The bracket [t_in, t_out] (either order): signed distance <= 0 at t_in, > 0 at t_out.
  const bool first_inside = s0 <= 0;
  double t_in = first_inside ? 0 : 1, t_out = 1 - t_in, f_in = first_inside ? s0 : s1, f_out = first_inside ? s1 : s0;
  const double length = (p1 - p0).norm();
  int side = 0;
  for (int iteration = 0; iteration < 100 && std::abs(t_out - t_in) * length > 1e-6 && f_out != f_in; ++iteration) {
    const double t = (t_in * f_out - t_out * f_in) / (f_out - f_in);
    const double f = g.sample_sdf(p0 + t * (p1 - p0));
    if (!std::isfinite(f)) break;
    if (f <= 0) {
      t_in = t, f_in = f;
      if (side == -1) f_out *= 0.5;  // Illinois: the end kept twice has its value halved
      side = -1;
    } else {
      t_out = t, f_out = f;
      if (side == 1) f_in *= 0.5;
      side = 1;
    }
  }
  return std::clamp(t_in, 1e-4, 1 - 1e-4);
}

struct PairHash {
  std::size_t operator()(const std::pair<std::int64_t, std::int64_t>& p) const {
    return std::hash<std::int64_t>()(p.first * 0x9E3779B97F4A7C15LL ^ p.second);
  }
};

// An edge's ends, smaller first, by value (std::minmax<std::int64_t> of two ints returns
// references to the converted temporaries, dangling after the statement).
std::pair<std::int64_t, std::int64_t> ordered_edge(std::int64_t a, std::int64_t b) { return {std::min(a, b), std::max(a, b)}; }

// Vertices made on the edges of something (grid edges, triangle edges), one per edge.
struct EdgeVertices {
  std::unordered_map<std::pair<std::int64_t, std::int64_t>, int, PairHash> index;
  std::vector<Eigen::Vector3d> position;
  std::vector<double> sdf;
  int get(std::int64_t a, std::int64_t b, const std::function<std::pair<Eigen::Vector3d, double>()>& make) {
    const auto key = std::minmax(a, b);
    auto [it, added] = index.try_emplace({key.first, key.second}, int(position.size()));
    if (added) {
      const auto [p, s] = make();
      position.push_back(p);
      sdf.push_back(s);
    }
    return it->second;
  }
};

// Face-connected components: per face, the index of its component (numbered in order of first face).
std::vector<int> face_components(const TriangleMesh& mesh) {
  const auto nf = std::size_t(mesh.F.rows());
  std::vector<std::size_t> parent(nf);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::unordered_map<std::pair<std::int64_t, std::int64_t>, std::size_t, PairHash> first;
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const auto e = ordered_edge(mesh.F(Eigen::Index(f), k), mesh.F(Eigen::Index(f), (k + 1) % 3));
      auto [it, added] = first.try_emplace({e.first, e.second}, f);
      if (!added) {
        const std::size_t a = find(it->second), b = find(f);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the smallest face
      }
    }
  std::vector<int> component(nf, -1), number(nf, -1);
  int count = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t r = find(f);
    if (number[r] < 0) number[r] = count++;
    component[f] = number[r];
  }
  return component;
}

// The faces `keep` of a mesh with its vertices renumbered in order of first use.
TriangleMesh submesh(const Eigen::Ref<const Vertices>& V, const std::vector<std::array<int, 3>>& faces) {
  std::unordered_map<int, int> renumber;
  std::vector<int> used;
  TriangleMesh out;
  out.F.resize(Eigen::Index(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      auto [it, added] = renumber.try_emplace(faces[f][std::size_t(k)], int(used.size()));
      if (added) used.push_back(faces[f][std::size_t(k)]);
      out.F(Eigen::Index(f), k) = it->second;
    }
  out.V.resize(Eigen::Index(used.size()), 3);
  for (std::size_t v = 0; v < used.size(); ++v) out.V.row(Eigen::Index(v)) = V.row(used[v]);
  return out;
}

// The edges of a mesh that one face uses, in increasing order (by sorting: a hash map of the
// voxels' level set's edges took a third of a bunny level's extraction).
std::vector<std::array<int, 2>> border_edges(const TriangleMesh& mesh) {
  std::vector<std::pair<std::int64_t, std::int64_t>> edges;
  edges.reserve(std::size_t(3 * mesh.F.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) edges.push_back(ordered_edge(mesh.F(f, k), mesh.F(f, (k + 1) % 3)));
  std::sort(edges.begin(), edges.end());
  std::vector<std::array<int, 2>> out;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j == i + 1) out.push_back({int(edges[i].first), int(edges[i].second)});
    i = j;
  }
  return out;
}

// Segments binned in cubic cells, for whether a point lies within `reach` of one of them.
class SegmentCells {
 public:
  SegmentCells(const VolumeField& g, double cell, double reach) : g_(g), cell_(cell), reach_(reach) {}
  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const std::size_t s = segments_.size();
    segments_.emplace_back(a, b);
    const Eigen::Vector3d lo = a.cwiseMin(b).array() - reach_, hi = a.cwiseMax(b).array() + reach_;
    const auto c0 = cell(lo), c1 = cell(hi);
    for (std::int64_t k = c0[2]; k <= c1[2]; ++k)
      for (std::int64_t j = c0[1]; j <= c1[1]; ++j)
        for (std::int64_t i = c0[0]; i <= c1[0]; ++i) cells_[key(i, j, k)].push_back(s);
  }
  bool near(const Eigen::Vector3d& p) const {
    const auto c = cell(p);
    const auto it = cells_.find(key(c[0], c[1], c[2]));
    if (it == cells_.end()) return false;
    for (const std::size_t s : it->second) {
      const auto& [a, b] = segments_[s];
      const Eigen::Vector3d d = b - a;
      const double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
      if ((a + t * d - p).squaredNorm() <= reach_ * reach_) return true;
    }
    return false;
  }

 private:
  std::array<std::int64_t, 3> cell(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d x = ((p - g_.origin) / cell_).array().floor();
    return {std::int64_t(x.x()), std::int64_t(x.y()), std::int64_t(x.z())};
  }
  std::int64_t key(std::int64_t i, std::int64_t j, std::int64_t k) const { return i + (std::int64_t(1) << 20) * (j + (std::int64_t(1) << 20) * k); }
  const VolumeField& g_;
  double cell_, reach_;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segments_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

// A piece and its border edges (computed once: sorting a voxels' piece's edges is a tenth
// of a bunny level's extraction).
struct Bordered {
  const TriangleMesh* mesh;
  std::vector<std::array<int, 2>> border;
};

// Whether the borders of `pieces` lie within the cells' reach of their segments and, where
// `field` is given, no farther outside the part than `outside`: at their vertices and at
// points at most `spacing` apart along their edges (the coarse pieces of a 1 mm wall broke
// off across it, on edges whose ends lie on its two faces).
bool borders_near(const std::vector<Bordered>& pieces, const SegmentCells& cells, double spacing,
                  const VolumeField* field = nullptr, double outside = 0) {
  for (const Bordered& m : pieces)
    for (const auto& e : m.border) {
      const Eigen::Vector3d a = m.mesh->V.row(e[0]).transpose(), b = m.mesh->V.row(e[1]).transpose();
      const int n = std::max(1, int(std::ceil((b - a).norm() / spacing)));
      for (int k = 0; k <= n; ++k) {
        const Eigen::Vector3d p = a + (double(k) / n) * (b - a);
        if (!cells.near(p) || (field && field->sample_sdf(p) > outside)) return false;
      }
    }
  return true;
}

// Marks the vertices of polyline[first .. last] that Douglas-Peucker simplification keeps at
// `tolerance` (the ends are kept by the caller).
void douglas_peucker(const TriangleMesh& m, const std::vector<int>& polyline, std::size_t first, std::size_t last,
                     double tolerance, std::vector<bool>& keep) {
  if (last <= first + 1) return;
  const Eigen::Vector3d a = m.V.row(polyline[first]).transpose(), b = m.V.row(polyline[last]).transpose(), d = b - a;
  double far = -1;
  std::size_t at = first;
  for (std::size_t k = first + 1; k < last; ++k) {
    const Eigen::Vector3d p = m.V.row(polyline[k]).transpose();
    const double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    if (const double e = (a + t * d - p).norm(); e > far) far = e, at = k;
  }
  if (far <= tolerance) return;
  keep[std::size_t(polyline[at])] = true;
  douglas_peucker(m, polyline, first, at, tolerance, keep);
  douglas_peucker(m, polyline, at, last, tolerance, keep);
}

}  // namespace

std::vector<bool> border_corners(const TriangleMesh& mesh, double tolerance) {
  std::vector<std::vector<int>> next(std::size_t(mesh.V.rows()));
  for (const auto& e : border_edges(mesh)) next[std::size_t(e[0])].push_back(e[1]), next[std::size_t(e[1])].push_back(e[0]);
  std::vector<bool> keep(next.size(), false);
  std::unordered_map<std::pair<std::int64_t, std::int64_t>, bool, PairHash> walked;
  // The border as polylines: between vertices on other than two border edges (bow ties,
  // kept), then the closed loops left, each from its smallest vertex (kept) and split at the
  // vertex farthest from it.
  auto walk = [&](int from, int to) {
    std::vector<int> line{from};
    for (int prev = from, at = to;;) {
      walked[ordered_edge(prev, at)] = true;
      line.push_back(at);
      if (next[std::size_t(at)].size() != 2 || at == from) break;
      const int step = next[std::size_t(at)][0] == prev ? next[std::size_t(at)][1] : next[std::size_t(at)][0];
      prev = at, at = step;
    }
    return line;
  };
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t v = 0; v < next.size(); ++v) {
      if (next[v].empty() || (pass == 0) == (next[v].size() == 2)) continue;
      for (const int w : next[v]) {
        if (walked.count(ordered_edge(int(v), w))) continue;
        keep[v] = true;
        std::vector<int> line = walk(int(v), w);
        std::size_t split = line.size() - 1;
        if (line.back() == int(v) && line.size() > 3) {  // a closed loop: split at the farthest vertex
          double far = -1;
          for (std::size_t k = 1; k + 1 < line.size(); ++k)
            if (const double d = (mesh.V.row(line[k]) - mesh.V.row(Eigen::Index(v))).norm(); d > far) far = d, split = k;
          keep[std::size_t(line[split])] = true;
          douglas_peucker(mesh, line, 0, split, tolerance, keep);
        }
        douglas_peucker(mesh, line, line.back() == int(v) ? split : 0, line.size() - 1, tolerance, keep);
        keep[std::size_t(line.back())] = true;
      }
    }
  return keep;
}

std::vector<TriangleMesh> level_pieces(const LevelCubes& cubes, const LevelCubes& voxels, double delta, double tolerance,
                                       double shortfall) {
  std::vector<TriangleMesh> fine = connected_patches(clipped_level_set(voxels, delta));
  if (cubes.stride() == 1) return fine;
  std::vector<TriangleMesh> coarse = connected_patches(clipped_level_set(cubes, delta));
  const VolumeField& g = cubes.field();
  // Groups (union-find over coarse pieces 0 .. C-1 and fine pieces C ..): a coarse vertex
  // joins the fine pieces with a vertex in its voxel or the 26 around it.
  const std::size_t nc = coarse.size(), n = nc + fine.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto voxel = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d x = ((p - g.origin) / g.h).array().floor();
    return std::array<std::int64_t, 3>{std::int64_t(x.x()), std::int64_t(x.y()), std::int64_t(x.z())};
  };
  // (voxel, fine piece) for every fine vertex, sorted: a coarse vertex's neighbours by binary search
  std::vector<std::pair<std::int64_t, std::size_t>> fine_at;
  auto key = [&](std::int64_t i, std::int64_t j, std::int64_t k) { return i + (g.nx + 2) * (j + (g.ny + 2) * k); };
  for (std::size_t f = 0; f < fine.size(); ++f)
    for (Eigen::Index v = 0; v < fine[f].V.rows(); ++v) {
      const auto c = voxel(fine[f].V.row(v).transpose());
      fine_at.emplace_back(key(c[0], c[1], c[2]), f);
    }
  std::sort(fine_at.begin(), fine_at.end());
  fine_at.erase(std::unique(fine_at.begin(), fine_at.end()), fine_at.end());
  for (std::size_t c = 0; c < nc; ++c)
    for (Eigen::Index v = 0; v < coarse[c].V.rows(); ++v) {
      const auto x = voxel(coarse[c].V.row(v).transpose());
      for (int d = 0; d < 27; ++d) {
        const std::int64_t k = key(x[0] + d % 3 - 1, x[1] + d / 3 % 3 - 1, x[2] + d / 9 - 1);
        for (auto it = std::lower_bound(fine_at.begin(), fine_at.end(), std::pair<std::int64_t, std::size_t>{k, 0});
             it != fine_at.end() && it->first == k; ++it) {
          const std::size_t a = find(c), b = find(nc + it->second);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
      }
    }
  // Per group, in order of its smallest member: the coarse pieces if faithful, else the fine.
  std::vector<std::vector<std::size_t>> members(n);
  for (std::size_t x = 0; x < n; ++x) members[find(x)].push_back(x);
  std::vector<TriangleMesh> out;
  const double cell = cubes.stride() * g.h;
  for (const auto& group : members) {
    if (group.empty()) continue;
    std::vector<const TriangleMesh*> mc, mf;
    for (const std::size_t x : group) (x < nc ? mc : mf).push_back(x < nc ? &coarse[x] : &fine[x - nc]);
    // (as many pieces either way: the coarse lattice neither breaks a piece nor joins two)
    bool faithful = !mc.empty() && mc.size() == mf.size();
    if (faithful) {
      std::vector<Bordered> bc, bf;
      for (const TriangleMesh* m : mc) bc.push_back({m, border_edges(*m)});
      for (const TriangleMesh* m : mf) bf.push_back({m, border_edges(*m)});
      SegmentCells coarse_border(g, cell, shortfall), fine_border(g, cell, shortfall);
      for (const Bordered& m : bc)
        for (const auto& e : m.border) coarse_border.add(m.mesh->V.row(e[0]).transpose(), m.mesh->V.row(e[1]).transpose());
      for (const Bordered& m : bf)
        for (const auto& e : m.border) fine_border.add(m.mesh->V.row(e[0]).transpose(), m.mesh->V.row(e[1]).transpose());
      faithful = borders_near(bf, coarse_border, g.h) && borders_near(bc, fine_border, 0.5 * g.h, &g, tolerance);
    }
    // (a coarse piece with no fine piece near lies where the voxels' level set has no known
    // cube: beyond the band, outside the part)
    for (const TriangleMesh* m : (faithful ? mc : mf)) out.push_back(*m);
  }
  return out;
}

LevelCubes::LevelCubes(const VolumeField& g, int stride) : field_(g), stride_(std::max(1, stride)), bucket_(g.h * stride_) {
  const std::int64_t s = stride_;
  const std::int64_t cx = (g.nx - 1) / s, cy = (g.ny - 1) / s, cz = (g.nz - 1) / s;
  std::vector<std::pair<std::int64_t, std::int64_t>> spans;  // per kept cube: bucket range
  std::vector<std::int64_t> ids;
  std::int64_t buckets = 0;
  for (std::int64_t k = 0; k < cz; ++k)
    for (std::int64_t j = 0; j < cy; ++j)
      for (std::int64_t i = 0; i < cx; ++i) {
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        bool known = true;
        for (int c = 0; c < 8 && known; ++c) {
          const float v = g.u[std::size_t(g.index(s * (i + (c & 1)), s * (j + (c >> 1 & 1)), s * (k + (c >> 2 & 1))))];
          known = std::isfinite(v);
          lo = std::min(lo, v), hi = std::max(hi, v);
        }
        if (!known) continue;
        // Extrapolated values outside the part can be negative by the base: no level is there.
        const std::int64_t b0 = std::max<std::int64_t>(0, std::int64_t(std::floor(lo / bucket_)));
        const std::int64_t b1 = std::max<std::int64_t>(0, std::int64_t(std::floor(hi / bucket_)));
        spans.emplace_back(b0, b1);
        ids.push_back(g.index(s * i, s * j, s * k));
        buckets = std::max(buckets, b1 + 1);
      }
  offsets_.assign(std::size_t(buckets + 1), 0);
  for (const auto& [b0, b1] : spans)
    for (std::int64_t b = b0; b <= b1; ++b) ++offsets_[std::size_t(b + 1)];
  std::partial_sum(offsets_.begin(), offsets_.end(), offsets_.begin());
  cubes_.resize(std::size_t(offsets_.back()));
  std::vector<std::int64_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t c = 0; c < ids.size(); ++c)
    for (std::int64_t b = spans[c].first; b <= spans[c].second; ++b) cubes_[std::size_t(fill[std::size_t(b)]++)] = ids[c];
  for (std::size_t v = 0; v < g.u.size(); ++v)
    if (g.sdf[v] < 0 && std::isfinite(g.u[v])) max_inside_ = std::max(max_inside_, double(g.u[v]));
}

std::vector<std::int64_t> LevelCubes::crossing(double delta) const {
  std::vector<std::int64_t> out;
  const std::int64_t b = std::int64_t(std::floor(delta / bucket_));
  if (b < 0 || b + 1 >= std::int64_t(offsets_.size())) return out;
  const VolumeField& g = field_;
  const std::int64_t s = stride_;
  for (std::int64_t c = offsets_[std::size_t(b)]; c < offsets_[std::size_t(b + 1)]; ++c) {
    const std::int64_t base = cubes_[std::size_t(c)];
    bool below = false, above = false;
    for (int k = 0; k < 8; ++k) {
      const float v = g.u[std::size_t(base + s * ((k & 1) + g.nx * ((k >> 1 & 1) + g.ny * (k >> 2 & 1))))];
      (v < delta ? below : above) = true;
    }
    if (below && above) out.push_back(base);
  }
  return out;
}

TriangleMesh clipped_level_set(const LevelCubes& cubes, double delta) {
  const VolumeField& g = cubes.field();
  const std::int64_t s = cubes.stride();
  auto position = [&](std::int64_t v) { return g.position(v % g.nx, (v / g.nx) % g.ny, v / (g.nx * g.ny)); };
  // The level's point on the voxel tetrahedron edge from node `lo` (below δ) to `hi`, and the
  // signed distance there.
  auto on_edge = [&](std::int64_t lo, std::int64_t hi) {
    const double t = crossing_parameter(g.u[std::size_t(lo)], g.u[std::size_t(hi)], delta);
    return std::pair{Eigen::Vector3d(position(lo) + t * (position(hi) - position(lo))),
                     double(g.sdf[std::size_t(lo)]) + t * (double(g.sdf[std::size_t(hi)]) - double(g.sdf[std::size_t(lo)]))};
  };
  // The level's point on a coarse tetrahedron edge: the first crossing of the voxels' piecewise-
  // linear field from the lower-numbered end, over the stride's nodes along it (all known but
  // where the band ends inside the cube: then the coarse ends' linear interpolant).
  auto on_coarse_edge = [&](std::int64_t a, std::int64_t b) {
    const std::int64_t lo = std::min(a, b), d = (std::max(a, b) - lo) / s;
    for (std::int64_t k = 0; k < s; ++k) {
      const std::int64_t p = lo + k * d, q = p + d;
      const float up = g.u[std::size_t(p)], uq = g.u[std::size_t(q)];
      if (!std::isfinite(up) || !std::isfinite(uq)) break;
      if ((up < delta) != (uq < delta)) return up < delta ? on_edge(p, q) : on_edge(q, p);
    }
    return g.u[std::size_t(a)] < delta ? on_edge(a, b) : on_edge(b, a);
  };
  // Marching tetrahedra: vertices on the coarse tetrahedra's edges, triangles oriented up the field.
  EdgeVertices iso;
  std::vector<std::array<int, 3>> triangles;
  for (const std::int64_t base : cubes.crossing(delta)) {
    std::array<std::int64_t, 8> node;
    for (int c = 0; c < 8; ++c) node[std::size_t(c)] = base + s * ((c & 1) + g.nx * ((c >> 1 & 1) + g.ny * (c >> 2 & 1)));
    for (const auto& tet : kTetrahedra) {
      std::vector<std::int64_t> below, above;
      for (int c : tet) (g.u[std::size_t(node[std::size_t(c)])] < delta ? below : above).push_back(node[std::size_t(c)]);
      if (below.empty() || above.empty()) continue;
      auto cut = [&](std::int64_t a, std::int64_t b) { return iso.get(a, b, [&] { return on_coarse_edge(a, b); }); };
      std::vector<int> polygon;
      if (below.size() == 1)
        polygon = {cut(below[0], above[0]), cut(below[0], above[1]), cut(below[0], above[2])};
      else if (above.size() == 1)
        polygon = {cut(below[0], above[0]), cut(below[1], above[0]), cut(below[2], above[0])};
      else
        polygon = {cut(below[0], above[0]), cut(below[0], above[1]), cut(below[1], above[1]), cut(below[1], above[0])};
      Eigen::Vector3d up = Eigen::Vector3d::Zero();
      for (auto v : above) up += position(v) / double(above.size());
      for (auto v : below) up -= position(v) / double(below.size());
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
        std::array<int, 3> t{polygon[0], polygon[k], polygon[k + 1]};
        const Eigen::Vector3d n = (iso.position[std::size_t(t[1])] - iso.position[std::size_t(t[0])])
                                      .cross(iso.position[std::size_t(t[2])] - iso.position[std::size_t(t[0])]);
        if (n.dot(up) < 0) std::swap(t[1], t[2]);
        triangles.push_back(t);
      }
    }
  }
  // Clip to the part (signed distance <= 0), each triangle where the signed distance changes
  // sign along its edges; vertices are the iso vertices kept and one per edge cut.
  const std::int64_t n_iso = std::int64_t(iso.position.size());
  EdgeVertices cuts;
  std::vector<int> kept_iso(iso.position.size(), -1);
  Vertices V;
  std::vector<Eigen::Vector3d> out_points;
  auto keep_iso = [&](int v) {
    if (kept_iso[std::size_t(v)] < 0) {
      kept_iso[std::size_t(v)] = int(out_points.size());
      out_points.push_back(iso.position[std::size_t(v)]);
    }
    return kept_iso[std::size_t(v)];
  };
  std::vector<int> cut_index;  // cut vertex -> output vertex
  std::vector<std::array<int, 3>> faces;
  for (const auto& t : triangles) {
    std::vector<int> polygon;
    for (int k = 0; k < 3; ++k) {
      const int a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
      const double sa = iso.sdf[std::size_t(a)], sb = iso.sdf[std::size_t(b)];
      if (sa <= 0) polygon.push_back(keep_iso(a));
      if ((sa <= 0) != (sb <= 0)) {
        const int c = cuts.get(n_iso + a, n_iso + b, [&] {
          // From the edge's lower-numbered end, so both faces agree.
          const int lo = std::min(a, b), hi = std::max(a, b);
          const Eigen::Vector3d p0 = iso.position[std::size_t(lo)], p1 = iso.position[std::size_t(hi)];
          const double u = surface_crossing(g, p0, p1, iso.sdf[std::size_t(lo)], iso.sdf[std::size_t(hi)]);
          return std::pair{Eigen::Vector3d(p0 + u * (p1 - p0)), 0.0};
        });
        if (std::size_t(c) >= cut_index.size()) {
          cut_index.push_back(int(out_points.size()));
          out_points.push_back(cuts.position[std::size_t(c)]);
        }
        polygon.push_back(cut_index[std::size_t(c)]);
      }
    }
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) faces.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }
  V.resize(Eigen::Index(out_points.size()), 3);
  for (std::size_t v = 0; v < out_points.size(); ++v) V.row(Eigen::Index(v)) = out_points[v].transpose();
  return submesh(V, faces);
}

std::vector<TriangleMesh> connected_patches(const TriangleMesh& mesh) {
  const std::vector<int> component = face_components(mesh);
  const int count = component.empty() ? 0 : *std::max_element(component.begin(), component.end()) + 1;
  std::vector<std::vector<std::array<int, 3>>> faces(static_cast<std::size_t>(count));
  for (std::size_t f = 0; f < component.size(); ++f)
    faces[std::size_t(component[f])].push_back({mesh.F(Eigen::Index(f), 0), mesh.F(Eigen::Index(f), 1), mesh.F(Eigen::Index(f), 2)});
  std::vector<TriangleMesh> out;
  for (const auto& f : faces) out.push_back(submesh(mesh.V, f));
  return out;
}

TriangleMesh remeshed_patch(const TriangleMesh& patch, double edge, double tolerance) {
  const std::vector<bool> corner = border_corners(patch, tolerance);
  cgal::Surface s = cgal::to_surface(patch);
  auto keep = s.add_property_map<cgal::Surface::Vertex_index, bool>("v:corner", false).first;
  for (std::size_t v = 0; v < corner.size(); ++v)
    keep[cgal::Surface::Vertex_index(static_cast<cgal::Surface::size_type>(v))] = corner[v];
  CGAL::Polygon_mesh_processing::isotropic_remeshing(
      faces(s), edge, s, CGAL::parameters::number_of_iterations(1).protect_constraints(false).vertex_is_constrained_map(keep));
  return cgal::to_triangle_mesh(s);
}

}  // namespace isolayer::slice
