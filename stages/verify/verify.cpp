#include "verify.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>

#include "bead_support.h"
#include "error.h"
#include "solid_columns.h"
#include "surface_trees.h"
#include "voxel_grid.h"

namespace isolayer::verify {
namespace {

using post::fixed;  // the G*-code's fixed-point text

constexpr double kHalfDiagonal = 0.8660254037844386;  // √3 / 2

// Marks every voxel whose centre lies in a bead sample's box with the smallest print-order
// index of the samples that hold it. Along the path the box reaches half a voxel beyond the
// sample, so that consecutive samples on a curve leave no gap between them.
std::vector<std::int32_t> rasterize_beads(const PlanSamples& plan, const GridFrame& frame) {
  std::vector<std::int32_t> first(frame.size(), MinPyramid::kEmpty);
  for (std::size_t s = 0; s < plan.beads.size(); ++s) {
    const BeadSample& b = plan.beads[s];
    const Eigen::Vector3d c = b.centre();
    const Eigen::Vector3d half(0.5 * b.length + 0.5 * frame.voxel, 0.5 * b.width, 0.5 * b.thickness);
    Eigen::Vector3d extent = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a)
      extent[a] = half[0] * std::abs(b.along[a]) + half[1] * std::abs(b.across[a]) + half[2] * std::abs(b.axis[a]);
    const Cell lo = frame.cell(c - extent), hi = frame.cell(c + extent);
    for (int k = std::max(0, lo[2]); k <= std::min(frame.dims[2] - 1, hi[2]); ++k)
      for (int j = std::max(0, lo[1]); j <= std::min(frame.dims[1] - 1, hi[1]); ++j)
        for (int i = std::max(0, lo[0]); i <= std::min(frame.dims[0] - 1, hi[0]); ++i) {
          const Eigen::Vector3d d = frame.centre(i, j, k) - c;
          if (std::abs(d.dot(b.along)) > half[0] || std::abs(d.dot(b.across)) > half[1] || std::abs(d.dot(b.axis)) > half[2])
            continue;
          auto& v = first[frame.index(i, j, k)];
          v = std::min(v, static_cast<std::int32_t>(s));
        }
  }
  return first;
}

// Each bead sample's box: its width across, τ along the axis below the tip, its length along the path.
std::vector<BeadBox> bead_boxes(const PlanSamples& plan) {
  std::vector<BeadBox> boxes(plan.beads.size());
  for (std::size_t s = 0; s < plan.beads.size(); ++s) {
    const BeadSample& b = plan.beads[s];
    boxes[s] = {b.centre(), b.along, b.across, b.axis, Eigen::Vector3d(0.5 * b.length, 0.5 * b.width, 0.5 * b.thickness)};
  }
  return boxes;
}

// Dilates a mask by `r` voxels in every axis (a box of side 2r + 1, separable).
std::vector<unsigned char> dilate(std::vector<unsigned char> mask, const GridFrame& f, int r) {
  if (r <= 0) return mask;
  std::vector<unsigned char> tmp(mask.size());
  const std::size_t stride[3] = {1, std::size_t(f.dims[0]), std::size_t(f.dims[0]) * f.dims[1]};
  for (int a = 0; a < 3; ++a) {
    tbb::parallel_for(0, f.dims[2], [&](int k) {
      for (int j = 0; j < f.dims[1]; ++j)
        for (int i = 0; i < f.dims[0]; ++i) {
          const int c[3] = {i, j, k};
          const std::size_t at = f.index(i, j, k);
          unsigned char v = 0;
          for (int d = -r; d <= r && !v; ++d) {
            const int n = c[a] + d;
            if (n >= 0 && n < f.dims[a]) v = mask[at + std::ptrdiff_t(d) * std::ptrdiff_t(stride[a])];
          }
          tmp[at] = v;
        }
    });
    mask.swap(tmp);
  }
  return mask;
}

// The largest connected (6-neighbour) regions of interior voxels no bead reaches.
std::vector<UncoveredRegion> uncovered_regions(const std::vector<unsigned char>& interior,
                                               const std::vector<unsigned char>& covered, const GridFrame& f) {
  std::vector<unsigned char> seen(interior.size(), 0);
  std::vector<UncoveredRegion> regions;
  std::vector<Cell> queue;
  const double v3 = f.voxel * f.voxel * f.voxel;
  for (int k = 0; k < f.dims[2]; ++k)
    for (int j = 0; j < f.dims[1]; ++j)
      for (int i = 0; i < f.dims[0]; ++i) {
        const std::size_t at = f.index(i, j, k);
        if (!interior[at] || covered[at] || seen[at]) continue;
        seen[at] = 1;
        queue.assign(1, Cell{i, j, k});
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        Eigen::Vector3d lo = f.centre(i, j, k), hi = lo;
        for (std::size_t q = 0; q < queue.size(); ++q) {
          const Cell c = queue[q];
          const Eigen::Vector3d p = f.centre(c[0], c[1], c[2]);
          sum += p, lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
          for (int n = 0; n < 6; ++n) {
            Cell m = c;
            m[n / 2] += (n % 2) ? 1 : -1;
            if (!f.contains(m)) continue;
            const std::size_t mi = f.index(m[0], m[1], m[2]);
            if (!interior[mi] || covered[mi] || seen[mi]) continue;
            seen[mi] = 1;
            queue.push_back(m);
          }
        }
        regions.push_back({double(queue.size()) * v3, sum / double(queue.size()), lo, hi});
      }
  std::stable_sort(regions.begin(), regions.end(), [](const auto& a, const auto& b) { return a.volume > b.volume; });
  if (regions.size() > 10) regions.resize(10);
  return regions;
}

std::string place(const Block& b, const Eigen::Vector3d& at) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << "layer " << b.mark.order << " (δ " << b.mark.delta << " mm) patch " << b.mark.patch << " pass "
    << b.mark.pass << "/" << b.mark.pass_count << " (G*-code line " << b.line << ") near (" << at.x() << ", " << at.y()
    << ", " << at.z() << ")";
  return s.str();
}


// The block with the largest figure `key`, or -1 when every block has none.
template <class Key>
int worst_block(const std::vector<BlockFigures>& figures, Key key) {
  int worst = -1;
  for (std::size_t b = 0; b < figures.size(); ++b)
    if (key(figures[b]) > 0 && (worst < 0 || key(figures[b]) > key(figures[std::size_t(worst)]))) worst = int(b);
  return worst;
}

void judge(VerifyResult& r, const VerifyOptions& o) {
  const VerifyThresholds& t = o.thresholds;
  if (r.volume_ratio < t.min_volume_ratio || r.volume_ratio > t.max_volume_ratio)
    r.failures.push_back("deposited volume is " + fixed(100 * r.volume_ratio, 1) + " % of the part's (allowed " +
                         fixed(100 * t.min_volume_ratio, 1) + "-" + fixed(100 * t.max_volume_ratio, 1) + " %)");
  if (r.coverage < t.min_coverage) {
    std::string where;
    if (!r.uncovered.empty()) {
      const auto& u = r.uncovered.front();
      where = "; the largest region no bead reaches is " + fixed(u.volume, 0) + " mm³ about (" + fixed(u.centre.x(), 1) +
              ", " + fixed(u.centre.y(), 1) + ", " + fixed(u.centre.z(), 1) + "), z " + fixed(u.lo.z(), 1) + " to " +
              fixed(u.hi.z(), 1) + " mm";
    }
    r.failures.push_back("beads reach " + fixed(100 * r.coverage, 1) + " % of the part's interior (at least " +
                         fixed(100 * t.min_coverage, 1) + " % required)" + where);
  }
  if (r.fraction_outside > t.max_outside) {
    const int b = worst_block(r.block_figures, [](const BlockFigures& f) { return double(f.outside); });
    r.failures.push_back(fixed(100 * r.fraction_outside, 2) + " % of bead samples lie outside the part (at most " +
                         fixed(100 * t.max_outside, 2) + " %); most in " +
                         place(r.blocks[std::size_t(b)], r.block_figures[std::size_t(b)].outside_at));
  }
  r.unsupported_limit = std::max(t.unsupported_floor, t.max_unsupported_ratio * r.planar_unsupported_area);
  if (r.unsupported_area > r.unsupported_limit) {
    const int b = worst_block(r.block_figures, [](const BlockFigures& f) { return f.unsupported_area; });
    r.failures.push_back("unsupported bead footprint " + fixed(r.unsupported_area, 0) + " mm² (at most " +
                         fixed(r.unsupported_limit, 0) + " mm²: a tenth of planar slicing's " +
                         fixed(r.planar_unsupported_area, 0) + " mm², or " + fixed(t.unsupported_floor, 0) +
                         "); most in " + place(r.blocks[std::size_t(b)], r.block_figures[std::size_t(b)].unsupported_at));
  }
  const std::size_t collisions = r.material_collisions + r.plate_collisions;
  if (collisions > t.max_collisions) {
    const int b = worst_block(r.block_figures, [](const BlockFigures& f) { return double(f.collisions); });
    r.failures.push_back("the printhead hits printed material on " + std::to_string(r.material_collisions) +
                         " and the build plate on " + std::to_string(r.plate_collisions) + " of " +
                         std::to_string(r.head_moves) + " moves (" + std::to_string(r.head_poses) + " poses checked); most in " +
                         (b >= 0 ? place(r.blocks[std::size_t(b)], r.block_figures[std::size_t(b)].collision_at)
                                 : std::string("travels before the first layer")));
  }
}

}  // namespace

CappedCone SupportCone::below(const Eigen::Vector3d& edge, const Eigen::Vector3d& down, double thickness) const {
  CappedCone c;
  c.apex = edge;
  c.axis = down;
  c.cos_half = 1 / ht;
  c.sin_half = std::sqrt(1 - c.cos_half * c.cos_half);
  c.radius = ht * thickness + tolerance;
  return c;
}

double enclosed_volume(const TriangleMesh& s) {
  double v = 0;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    v += a.dot(b.cross(c));
  }
  return v / 6;
}

double planar_unsupported_area(const TriangleMesh& part, double cell, double layer, const SupportCone& support,
                               std::size_t& layers) {
  const Eigen::Vector3d lo = part.V.colwise().minCoeff().transpose(), hi = part.V.colwise().maxCoeff().transpose();
  layers = static_cast<std::size_t>(std::ceil(hi.z() / layer - 1e-9));
  // The columns of the planar layers: cells of their own size, finer than the voxel, since
  // their staircase is the baseline's only error.
  const GridFrame f = frame_around({lo.x(), lo.y(), 0}, {hi.x(), hi.y(), 0}, cell, 2, std::numeric_limits<std::size_t>::max());
  const SolidColumns columns(part, f);
  // Layer k fills the columns inside the part at its mid-height, between k·τ0 and (k + 1)·τ0;
  // a column cell of it is a box of one cell square by τ0.
  const std::size_t nc = std::size_t(f.dims[0]) * f.dims[1];
  std::vector<unsigned char> below(nc, 0), here(nc, 0), unsupported(nc, 0);
  const CappedCone probe = support.below(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitZ(), layer);
  const double reach = probe.radius * probe.sin_half;  // the region's widest radius about its axis
  const int ring = static_cast<int>(std::ceil(reach / f.voxel + 0.5));
  std::size_t count = 0;
  for (std::size_t k = 0; k < layers; ++k) {
    const double z = (double(k) + 0.5) * layer;
    tbb::parallel_for(0, f.dims[1], [&](int j) {
      for (int i = 0; i < f.dims[0]; ++i) here[std::size_t(j) * f.dims[0] + i] = columns.inside(i, j, z);
    });
    tbb::parallel_for(0, f.dims[1], [&](int j) {
      for (int i = 0; i < f.dims[0]; ++i) {
        const std::size_t at = std::size_t(j) * f.dims[0] + i;
        unsupported[at] = 0;
        // On the plate, or right above a cell of the layer below (the cone's axis meets it).
        if (k == 0 || !here[at] || below[at]) continue;
        const Eigen::Vector3d top(f.origin.x() + i * f.voxel, f.origin.y() + j * f.voxel, (double(k) + 1) * layer);
        const CappedCone cone = support.below(top, -Eigen::Vector3d::UnitZ(), layer);
        bool held = false;
        for (int dj = -ring; dj <= ring && !held; ++dj)
          for (int di = -ring; di <= ring && !held; ++di) {
            const int ni = i + di, nj = j + dj;
            if (ni < 0 || nj < 0 || ni >= f.dims[0] || nj >= f.dims[1] || !below[std::size_t(nj) * f.dims[0] + ni]) continue;
            BeadBox cell;
            cell.centre = Eigen::Vector3d(f.origin.x() + ni * f.voxel, f.origin.y() + nj * f.voxel, (double(k) - 0.5) * layer);
            cell.half = Eigen::Vector3d(0.5 * f.voxel, 0.5 * f.voxel, 0.5 * layer);
            held = intersects(cone, cell);
          }
        unsupported[at] = !held;
      }
    });
    for (std::size_t at = 0; at < nc; ++at) count += unsupported[at];
    below.swap(here);
  }
  return double(count) * f.voxel * f.voxel;
}

namespace {
// The plate alone, for the head's pieces (the material is voxel centres, tested exactly).
class PlateObstacle final : public machine::Obstacles {
 public:
  explicit PlateObstacle(const machine::BuildPlate& plate) : plate_(plate) {}
  machine::HeadHit within(const Eigen::Vector3d& c, double radius) const override {
    return plate_.distance(c) < radius ? machine::HeadHit::plate : machine::HeadHit::none;
  }

 private:
  const machine::BuildPlate& plate_;
};
}  // namespace

VerifyResult verify_plan(const std::vector<post::Move>& moves, const TriangleMesh& part, const VerifyOptions& o,
                         const MachineRun* machine) {
  VerifyResult r;
  const PlanSamples plan = sample_plan(moves, o.sampling);
  r.blocks = plan.blocks;
  r.voxel = o.voxel;
  r.part_volume = enclosed_volume(part);
  r.deposited_volume = plan.deposited_volume;
  r.volume_ratio = r.part_volume > 0 ? r.deposited_volume / r.part_volume : 0;
  r.samples = plan.beads.size();

  Eigen::Vector3d lo = part.V.colwise().minCoeff().transpose(), hi = part.V.colwise().maxCoeff().transpose();
  if (!plan.beads.empty()) lo = lo.cwiseMin(plan.lo), hi = hi.cwiseMax(plan.hi);
  const GridFrame frame = frame_around(lo, hi, o.voxel, 3, o.max_voxels);
  const SolidColumns columns(part, frame);
  const std::vector<unsigned char> interior = columns.interior();
  const SupportCone support{o.ht_threshold, o.support_tolerance};
  // The planar baseline first: its grid is freed before the plan's is made.
  if (o.planar_layer > 0)
    r.planar_unsupported_area = planar_unsupported_area(part, o.planar_cell, o.planar_layer, support, r.planar_layers);
  const MinPyramid printed(frame, rasterize_beads(plan, frame));

  {  // Coverage.
    std::vector<unsigned char> mask(frame.size());
    for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = printed.values()[i] != MinPyramid::kEmpty;
    const std::vector<unsigned char> covered =
        dilate(std::move(mask), frame, static_cast<int>(std::floor(o.reach / o.voxel + 1e-9)));
    for (std::size_t i = 0; i < interior.size(); ++i) {
      r.interior_voxels += interior[i];
      r.covered_voxels += interior[i] && covered[i];
    }
    r.coverage = r.interior_voxels ? double(r.covered_voxels) / double(r.interior_voxels) : 0;
    r.uncovered = uncovered_regions(interior, covered, frame);
  }

  // Per bead sample: outside the part, and each edge's support against the earlier beads' boxes.
  const BeadBoxIndex boxes(bead_boxes(plan), std::max(2 * o.sampling.spacing, o.sampling.bead_width), o.max_voxels);
  part::SurfaceTrees trees;
  trees.add(part, 0);
  std::vector<unsigned char> outside(plan.beads.size(), 0);
  std::vector<double> unsupported(2 * plan.beads.size(), 0);  // width of each half-bead left unsupported, mm
  std::vector<Eigen::Vector3d> edge_at(2 * plan.beads.size());
  tbb::parallel_for(std::size_t(0), plan.beads.size(), [&](std::size_t s) {
    const BeadSample& b = plan.beads[s];
    const double width = b.width;
    const Eigen::Vector3d c = b.centre();
    const Cell cell = frame.cell(c);
    if (!(frame.contains(cell) && interior[frame.index(cell[0], cell[1], cell[2])]))
      outside[s] = std::sqrt(trees.nearest(c).squared_distance) > o.outside_tolerance;
    const std::int32_t before = plan.blocks[std::size_t(b.block)].first_sample;
    // A footprint point `inset` from the edge (towards the bead's centre line) held by earlier beads or the plate.
    auto held = [&](int side, double inset) {
      const CappedCone cone = support.below(b.tip + (side ? 1 : -1) * (0.5 * width - inset) * b.across, -b.axis, b.thickness);
      return cone.lowest_z() <= 0 || boxes.any_before(cone, before);
    };
    for (int side = 0; side < 2; ++side) {
      edge_at[2 * s + side] = b.tip + (side ? 0.5 : -0.5) * width * b.across;
      if (held(side, 0)) continue;
      // The unsupported width, as the planar baseline measures its footprint: how far in from the
      // edge the support begins (by bisection to 1/64 of the bead's width), the whole half-bead
      // where even its centre line is unsupported.
      double lo = 0, hi = 0.5 * width;
      if (held(side, hi))
        for (int step = 0; step < 5; ++step) {
          const double mid = 0.5 * (lo + hi);
          (held(side, mid) ? hi : lo) = mid;
        }
      unsupported[2 * s + side] = hi;
    }
  });

  // The head along every move, swept between its end poses (HeadChecker::sweep_steps),
  // against the plate (the head's pieces, where its reach comes down to it) and the voxel
  // centres of the material printed before the move (exactly, in the eroded solids). The pose
  // two moves share is checked once, as the end of the first (against its material: the
  // second's adds bead samples more than the laying length behind the nozzle).
  const machine::HeadChecker checker(o.head, o.check);
  const PlateObstacle plate(o.plate);
  std::vector<unsigned char> hit(plan.moves.size(), 0);  // 1 material, 2 plate
  std::vector<Eigen::Vector3d> hit_at(plan.moves.size(), Eigen::Vector3d::Zero());
  std::vector<std::size_t> poses(plan.moves.size(), 0);
  // The joints at both ends of every move, from the machine file.
  std::vector<std::pair<machine::JointPose, machine::JointPose>> joints;
  if (machine) {
    const auto at = [&](std::size_t line) {
      const auto it = machine->joints.find(line);
      if (it == machine->joints.end())
        throw InputError(machine->file + " has no line N" + std::to_string(line) +
                         " for the pose of print.gcode's line " + std::to_string(line) + ": the two files do not belong together");
      return it->second;
    };
    for (const HeadMove& move : plan.moves) joints.emplace_back(at(move.from_line), at(move.line));
  }
  tbb::parallel_for(std::size_t(0), plan.moves.size(), [&](std::size_t m) {
    const HeadMove& move = plan.moves[m];
    const bool shared_start = m > 0 && plan.moves[m - 1].to.tip == move.from.tip && plan.moves[m - 1].to.axis == move.from.axis;
    const int steps = machine ? checker.sweep_steps(move.from, move.to, o.sweep_tolerance, machine::table_turn(joints[m].first, joints[m].second))
                              : checker.sweep_steps(move.from, move.to, o.sweep_tolerance);
    for (int s = shared_start ? 1 : 0; s <= steps; ++s) {
      const double f = double(s) / steps;
      const machine::HeadPose pose = machine ? machine::table_between(move.from.tip, move.to.tip, joints[m].first, joints[m].second, f, machine->table)
                                             : machine::interpolate(move.from, move.to, f);
      ++poses[m];
      if (pose.tip.z() - checker.reach() < o.check.tolerance && checker.check(pose, plate) != machine::HeadHit::none) {
        hit[m] = 2, hit_at[m] = pose.tip;
        return;
      }
      Eigen::Vector3d at;
      if (move.before > 0 && printed.any_below(checker.at(pose), move.before, at)) {
        hit[m] = 1, hit_at[m] = at;
        return;
      }
    }
  });

  // Totals and the figures per block, in print order.
  r.block_figures.assign(plan.blocks.size(), BlockFigures{});
  for (std::size_t s = 0; s < plan.beads.size(); ++s) {
    const BeadSample& b = plan.beads[s];
    BlockFigures& f = r.block_figures[std::size_t(b.block)];
    ++f.samples;
    if (outside[s]) {
      if (f.outside++ == 0) f.outside_at = b.centre();
      ++r.outside_samples;
      r.outside.at.push_back(b.centre());
      r.outside.block.push_back(b.block);
    }
    for (int side = 0; side < 2; ++side) {
      ++r.edges;
      if (unsupported[2 * s + side] == 0) continue;
      const double area = unsupported[2 * s + side] * b.length;
      if (f.unsupported_area == 0) f.unsupported_at = edge_at[2 * s + side];
      f.unsupported_area += area;
      r.unsupported_area += area;
      ++r.unsupported_edges;
      r.unsupported.at.push_back(edge_at[2 * s + side]);
      r.unsupported.block.push_back(b.block);
    }
  }
  r.fraction_outside = r.samples ? double(r.outside_samples) / double(r.samples) : 0;
  r.head_moves = plan.moves.size();
  for (std::size_t p = 0; p < plan.moves.size(); ++p) {
    r.head_poses += poses[p];
    if (!hit[p]) continue;
    (hit[p] == 1 ? r.material_collisions : r.plate_collisions)++;
    r.collisions.at.push_back(hit_at[p]);
    r.collisions.block.push_back(plan.moves[p].block);
    // The material's own sample: the voxel's value is the first sample that printed it.
    std::int32_t hit_block = -1;
    if (hit[p] == 1) {
      const Cell c = frame.cell(hit_at[p]);
      const std::int32_t sample = printed.values()[frame.index(c[0], c[1], c[2])];
      hit_block = plan.beads[std::size_t(sample)].block;
    }
    r.collision_lines.push_back(plan.moves[p].line);
    r.collision_print.push_back(plan.moves[p].print);
    r.collision_hit_block.push_back(hit_block);
    r.print_collisions += plan.moves[p].print;
    r.same_block_collisions += hit_block >= 0 && hit_block == plan.moves[p].block;
    if (plan.moves[p].block >= 0) {
      BlockFigures& f = r.block_figures[std::size_t(plan.moves[p].block)];
      if (f.collisions++ == 0) f.collision_at = hit_at[p];
    }
  }

  judge(r, o);
  return r;
}

}  // namespace isolayer::verify
