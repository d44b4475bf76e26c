// isolayer-fill contours.h5 -o fill.h5: per layer patch, resampled loops, PCA frame (Eq. 6)
// and a planar triangulation (Fig. 8-9).
#include <tbb/parallel_for.h>

#include "contours_io.h"
#include "error.h"
#include "fill.h"
#include "fill_io.h"
#include "fill_params.h"
#include "log.h"
#include "parallel_each.h"
#include "stage_cli.h"

using namespace isolayer;

namespace {

void run(const StageContext& ctx) {
  const fill::FillOptions o = fill::options_from(ctx.params, ctx.process);
  const auto levels = contours::read_contours(ctx.inputs.at(0));
  std::vector<fill::FilledLevelPatch> patches;
  std::vector<std::vector<Points3>> loops;
  std::vector<Eigen::Vector3d> dps;
  for (std::size_t k = 0; k < levels.size(); ++k)
    for (const auto& p : levels[k].patches) {
      patches.push_back({static_cast<int>(k), levels[k].delta, {}});
      std::vector<Points3> l;
      for (int i : p.loops) l.push_back(levels[k].contour.loops[static_cast<std::size_t>(i)].points);
      loops.push_back(std::move(l));
      dps.push_back(p.frame.dp);
    }
  Progress progress("fill", static_cast<long>(patches.size()));
  parallel_each(
      patches.size(),
      [&](std::size_t i) {
        progress.step();
        patches[i].patch = fill::fill_patch(loops[i], dps[i], o);
      },
      [&](std::size_t i) { return "patch " + std::to_string(i) + " at δ = " + std::to_string(patches[i].delta); });
  std::size_t circle = 0, holed = 0, triangles = 0;
  for (const auto& p : patches) {
    circle += p.patch.flattening == fill::Flattening::CircleMap;
    holed += p.patch.flattening == fill::Flattening::HoledDiskMap;
    triangles += static_cast<std::size_t>(p.patch.planar.triangles.rows());
  }
  log_line(std::to_string(patches.size()) + " patches, " + std::to_string(triangles) + " triangles, " +
           std::to_string(circle) + " non-simple projections mapped to a circle, " + std::to_string(holed) +
           " with holes to a disk with circular holes");
  fill::write_fill(ctx.output, patches, ctx.provenance());
}

}  // namespace

int main(int argc, char** argv) {
  return stage_main(argc, argv,
                    {"fill", "Resample each layer patch's loops, flatten them (Eq. 6) and triangulate the plane region",
                     {"CONTOURS.h5"}, fill::param_specs(), run});
}
