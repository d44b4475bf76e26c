#include "decomposition.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "decomposition_steps.h"
#include "error.h"
#include "harmonic.h"
#include "log.h"
#include "mesh_geometry.h"
#include "parallel_each.h"
#include "point_text.h"

namespace isolayer::slice {
using part::PrintedPart;
using part::Thickness;
using namespace detail;

namespace {

// Unit face normals turned to the growth side (as they are, for a patch oriented already).
Points3 growth_normals(const LayerPatch& p) {
  Points3 n = face_normals(p.mesh);
  if (p.oriented) return n;
  for (Eigen::Index f = 0; f < n.rows(); ++f)
    if (n.row(f).dot(p.growth) < 0) n.row(f) = -n.row(f);
  return n;
}

// Cuts away the faces of a patch that touch a vertex thinner than `below` (a negative
// thickness: under printed material) and the vertices left unused; returns the share of the
// patch's area removed.
double trim_thinner_than(LayerPatch& p, double below) {
  std::vector<int> kept_faces;
  const Eigen::VectorXd area = face_areas(p.mesh);
  double removed_area = 0;
  if (p.mesh.F.rows() == 0) return 0;
  for (Eigen::Index f = 0; f < p.mesh.F.rows(); ++f) {
    if (p.thickness(p.mesh.F(f, 0)) >= below && p.thickness(p.mesh.F(f, 1)) >= below && p.thickness(p.mesh.F(f, 2)) >= below)
      kept_faces.push_back(static_cast<int>(f));
    else
      removed_area += area(f);
  }
  if (kept_faces.size() == static_cast<std::size_t>(p.mesh.F.rows())) return 0;
  const double total = area.sum();
  std::vector<int> new_index(static_cast<std::size_t>(p.mesh.V.rows()), -1);
  int n = 0;
  for (int f : kept_faces)
    for (int k = 0; k < 3; ++k)
      if (int& id = new_index[static_cast<std::size_t>(p.mesh.F(f, k))]; id < 0) id = n++;
  LayerPatch out = p;
  out.mesh.V.resize(n, 3);
  out.support.resize(n, 3);
  out.thickness.resize(n);
  for (std::size_t v = 0; v < new_index.size(); ++v) {
    const int i = new_index[v];
    if (i < 0) continue;
    out.mesh.V.row(i) = p.mesh.V.row(static_cast<Eigen::Index>(v));
    out.support.row(i) = p.support.row(static_cast<Eigen::Index>(v));
    out.thickness(i) = p.thickness(static_cast<Eigen::Index>(v));
  }
  out.mesh.F.resize(static_cast<Eigen::Index>(kept_faces.size()), 3);
  for (std::size_t i = 0; i < kept_faces.size(); ++i)
    for (int k = 0; k < 3; ++k) out.mesh.F(static_cast<Eigen::Index>(i), k) = new_index[static_cast<std::size_t>(p.mesh.F(kept_faces[i], k))];
  out.on_boundary = boundary_vertices(out.mesh);
  out.clipped = true;
  p = std::move(out);
  return total > 0 ? removed_area / total : 1.0;
}

// The layer patches of one level: fill, harmonic map, clip to the part (patches in parallel).
std::vector<LayerPatch> build_level(const contours::Level& level, const harmonic::SolidClipper& solid,
                                    const DecompositionOptions& o) {
  std::vector<LayerPatch> out(level.patches.size());
  parallel_each(
      out.size(),
      [&](std::size_t i) {
        const auto& patch = level.patches[i];
        std::vector<Points3> loops;
        for (int l : patch.loops) loops.push_back(level.contour.loops[static_cast<std::size_t>(l)].points);
        const fill::FilledPatch f = fill::fill_patch(loops, patch.frame.dp, o.fill);
        LayerPatch& p = out[i];
        p.delta = level.delta;
        p.growth = f.frame.dp;
        p.mesh = harmonic::harmonic_layer(f.planar, f.position, f.on_boundary);
        p.on_boundary = f.on_boundary;
        if (solid.outside_vertices(p.mesh, p.on_boundary, o.outside_tolerance) > 0) {
          // Clipping renumbers vertices: the boundary is then the clipped mesh's border.
          p.mesh = solid.clipped(p.mesh, o.outside_tolerance);
          p.clipped = true;
          p.on_boundary = boundary_vertices(p.mesh);
        }
      },
      [&](std::size_t i) { return "level δ = " + std::to_string(level.delta) + ", patch " + std::to_string(i); });
  return out;
}

}  // namespace

namespace detail {

// (decomposition_steps.h)
void measure(std::vector<LayerPatch>& patches, const PrintedPart& printed) {
  for (auto& p : patches) {
    p.thickness.resize(p.mesh.V.rows());
    p.support.resize(p.mesh.V.rows(), 3);
    tbb::parallel_for(Eigen::Index{0}, p.mesh.V.rows(), [&](Eigen::Index v) {
      const Thickness t = printed.exact_distance(p.mesh.V.row(v).transpose());
      p.thickness(v) = t.distance;
      p.support.row(v) = t.closest.transpose();
    });
  }
}

}  // namespace detail

namespace detail {

double min_thickness(const std::vector<LayerPatch>& patches) {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& p : patches)
    if (p.thickness.size()) m = std::min(m, p.thickness.minCoeff());
  return m;
}

}  // namespace detail

namespace detail {

// (decomposition_steps.h)
std::size_t passes_outside(const std::vector<LayerPatch>& patches, const harmonic::SolidClipper& solid, double tau_max,
                           double tolerance) {
  std::size_t count = 0;
  for (const auto& p : patches)
    count += tbb::parallel_reduce(
        tbb::blocked_range<Eigen::Index>(0, p.mesh.V.rows()), std::size_t{0},
        [&](const tbb::blocked_range<Eigen::Index>& r, std::size_t c) {
          for (Eigen::Index v = r.begin(); v != r.end(); ++v) {
            if (!(p.thickness(v) > tau_max)) continue;
            const int n = static_cast<int>(std::ceil(p.thickness(v) / tau_max));
            const Eigen::RowVector3d q = p.mesh.V.row(v), s = p.support.row(v);
            for (int k = 1; k < n; ++k)
              if (solid.outside(s + (double(k) / n) * (q - s), tolerance)) {
                ++c;
                break;
              }
          }
          return c;
        },
        std::plus<>());
  return count;
}

}  // namespace detail

namespace {

// Vertices of a level's layers at least `tau` thick.
long thick_vertices(const std::vector<LayerPatch>& patches, double tau) {
  long n = 0;
  for (const auto& p : patches) n += (p.thickness.array() >= tau).count();
  return n;
}

// The median vertex thickness of a level's layers.
double median_thickness(const std::vector<LayerPatch>& patches) {
  std::vector<double> t;
  for (const auto& p : patches) t.insert(t.end(), p.thickness.data(), p.thickness.data() + p.thickness.size());
  if (t.empty()) return 0;
  std::nth_element(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(t.size() / 2), t.end());
  return t[t.size() / 2];
}

// Sub-layer passes (Fig. 18) and HT ratios (Eq. 1) once a level is final. `layer_thickness`
// is the layer's nominal thickness τ: Eq. 10's mean for curved layers, the spacing for planar;
// where `per_unit` is given (volume layers with a rise), each vertex's own τ is
// layer_thickness · per_unit[patch](vertex): the interval over the field's |∇| there, what the
// layer is thick at that point were it not overhanging (Eq. 1 measures the overhang).
void finish(std::vector<LayerPatch>& patches, int order, double tau_max, double layer_thickness,
            const std::vector<Eigen::VectorXd>* per_unit = nullptr) {
  for (std::size_t i = 0; i < patches.size(); ++i) {
    LayerPatch& p = patches[i];
    p.order = order;
    p.passes.resize(static_cast<std::size_t>(p.mesh.V.rows()));
    for (Eigen::Index v = 0; v < p.mesh.V.rows(); ++v)
      p.passes[static_cast<std::size_t>(v)] = p.thickness(v) > tau_max ? static_cast<int>(std::ceil(p.thickness(v) / tau_max)) : 1;
    std::vector<double> ht;
    for (Eigen::Index v = 0; v < p.mesh.V.rows(); ++v) {
      const double mean = per_unit ? layer_thickness * (*per_unit)[i](v) : layer_thickness;
      if (p.on_boundary[static_cast<std::size_t>(v)] && mean > 0) ht.push_back(std::max(0.0, p.thickness(v)) / mean);
    }
    p.ht = Eigen::Map<Eigen::VectorXd>(ht.data(), static_cast<Eigen::Index>(ht.size()));
  }
}

// One build of a level: its contour and contour patches (make_level), and its layer patches.
struct Build {
  contours::Level level;
  std::vector<LayerPatch> patches;
};

Build build_at(const contours::FieldSurface& surface, double delta, double interval, const contours::LayerBelow& below,
               const harmonic::SolidClipper& solid, const DecompositionOptions& o) {
  Build b;
  b.level = contours::make_level(surface, surface.contour(delta + interval), interval, below);
  b.patches = build_level(b.level, solid, o);
  return b;
}

// What follows a build of a level if it is accepted: the layer below the next level, and
// the next level's step by Eq. 10 from it (nullopt at the top).
struct Following {
  contours::LayerBelow below;
  std::optional<contours::LevelStep> step;
};

Following following(const contours::FieldSurface& surface, const contours::Level& level,
                    const contours::LevelChoiceOptions& choice) {
  Following f{contours::layer_below(level.contour, level.patches), std::nullopt};
  f.step = contours::next_level(surface, level.delta, f.below, choice);
  return f;
}

// Builds of the next level's first attempt, started on another core while the current level
// is still being built and measured, on the guess that the current build will be accepted
// (it is for 74 of the bunny's 128 builds). A build is a pure function of (δ, Δδ, the layer
// below), so a guess that comes true gives exactly the build the loop would make; one that
// does not is dropped, its errors with it (they would never have happened).
class SpeculativeBuilds {
 public:
  ~SpeculativeBuilds() {
    for (auto& g : guesses_) g->group.wait();
  }
  void start(double delta, double interval, std::function<Build()> build) {
    auto g = std::make_unique<Guess>();
    g->delta = delta, g->interval = interval;
    Guess* raw = g.get();
    raw->group.run([raw, build = std::move(build)] {
      try {
        raw->build = build();
      } catch (...) {
        raw->error = std::current_exception();
      }
    });
    guesses_.push_back(std::move(g));
  }
  // The guessed build for (δ, Δδ) if there is one; guesses from below δ are dropped.
  std::optional<Build> take(double delta, double interval) {
    std::optional<Build> out;
    for (auto& g : guesses_) {
      if (g->delta != delta || g->interval != interval) continue;
      g->group.wait();
      if (g->error) std::rethrow_exception(g->error);
      out = std::move(g->build);
    }
    std::erase_if(guesses_, [&](const std::unique_ptr<Guess>& g) {
      if (g->delta > delta) return false;
      g->group.wait();
      return true;
    });
    return out;
  }

 private:
  struct Guess {
    double delta = 0, interval = 0;
    tbb::task_group group;
    std::optional<Build> build;
    std::exception_ptr error;
  };
  std::vector<std::unique_ptr<Guess>> guesses_;
};

}  // namespace

namespace detail {

// (decomposition_steps.h)
void check_nothing_left(const field::FieldResult& field, const Eigen::VectorXd& level, const PrintedPart& printed,
                        double delta, double tolerance, const std::string& why,
                        const std::function<std::string(Eigen::Index)>& hint,
                        const std::function<bool(Eigen::Index)>& too_thin, Decomposition::TooThin* thin) {
  std::vector<Eigen::Index> above;
  for (Eigen::Index v = 0; v < field.mesh.V.rows(); ++v)
    if (level(v) > delta) above.push_back(v);
  std::vector<double> distance(above.size());
  tbb::parallel_for(std::size_t{0}, above.size(), [&](std::size_t i) {
    distance[i] = std::abs(printed.exact_distance(field.mesh.V.row(above[i]).transpose()).distance);
  });
  if (too_thin && thin)
    for (std::size_t i = 0; i < above.size(); ++i) {  // in order: deterministic
      if (!(distance[i] > tolerance) || !too_thin(above[i])) continue;
      ++thin->vertices;
      if (distance[i] > thin->max_distance) thin->max_distance = distance[i], thin->worst = field.mesh.V.row(above[i]).transpose();
      distance[i] = 0;
    }
  const auto far = std::max_element(distance.begin(), distance.end());  // the first of equals: deterministic
  if (far == distance.end() || *far <= tolerance) return;
  const Eigen::Index v = above[static_cast<std::size_t>(far - distance.begin())];
  throw InputError("the decomposition ends below part of the part: " + why + ", but the part's vertex at " +
                   point_text(field.mesh.V.row(v).transpose()) + " lies " +
                   std::to_string(*far) + " mm from everything printed (more than τ_u = " + std::to_string(tolerance) + " mm)" +
                   (hint ? hint(v) : std::string()));
}

}  // namespace detail

namespace detail {

// (decomposition_steps.h)
void add_base(PrintedPart& printed, const field::FieldResult& field) {
  std::vector<int> faces;
  for (std::size_t f = 0; f < field.base.face_is_base.size(); ++f)
    if (field.base.face_is_base[f]) faces.push_back(static_cast<int>(f));
  TriangleMesh base;
  base.V = field.mesh.V;
  base.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) base.F.row(static_cast<Eigen::Index>(i)) = field.mesh.F.row(faces[i]);
  printed.add_surface(base, Points3(Eigen::RowVector3d::UnitZ().replicate(base.F.rows(), 1)));
}

}  // namespace detail

namespace detail {

// (decomposition_steps.h)
void cut_away(std::vector<LayerPatch>& patches, LevelRecord& record, double level_delta, bool gave_up, Decomposition& d,
              const DecompositionOptions& o) {
  if (record.min_thickness < o.tau_min) {
    for (std::size_t i = 0; i < patches.size(); ++i) {
      LayerPatch& p = patches[i];
      if (p.thickness.size() == 0) continue;
      const double deepest = p.thickness.minCoeff(), thickest = p.thickness.maxCoeff();
      if (thickest < o.tau_min) {
        ++d.thin_patches_left, d.thin_faces_left += static_cast<std::size_t>(p.mesh.F.rows());
        p.mesh.F.resize(0, 3);
        continue;
      }
      if (deepest >= (gave_up ? o.tau_min : 0.0)) continue;
      const Eigen::Index faces = p.mesh.F.rows();
      if (const double share = trim_thinner_than(p, -o.tau_max); share > o.max_trimmed_share)
        throw InputError("level δ = " + std::to_string(level_delta) + " (layer " + std::to_string(d.levels.size()) +
                         "), patch " + std::to_string(i) + ": " + std::to_string(100 * share) +
                         " % of its area lies deeper than τ_u under printed material (down to " + std::to_string(-deepest) +
                         " mm) after " + std::to_string(record.rectifications) +
                         " Eq. 11 rebuilds, more than slice.max_trimmed_share = " + std::to_string(o.max_trimmed_share));
      trim_thinner_than(p, 0.0);
      if (p.mesh.F.rows() < faces) ++d.trimmed_patches, d.trimmed_faces += static_cast<std::size_t>(faces - p.mesh.F.rows());
      if (!gave_up) continue;
      const Eigen::Index before = p.mesh.F.rows();
      trim_thinner_than(p, o.tau_min);
      d.thin_faces_left += static_cast<std::size_t>(before - p.mesh.F.rows());
    }
    std::erase_if(patches, [](const LayerPatch& p) { return p.mesh.F.rows() == 0; });
    record.min_thickness = min_thickness(patches);
  }
}

}  // namespace detail

namespace detail {

// (decomposition_steps.h)
void accept(Decomposition& d, PrintedPart& printed, LevelRecord record, std::vector<LayerPatch>& patches,
            double layer_thickness, double tau_max, const std::vector<Eigen::VectorXd>* per_unit) {
  finish(patches, static_cast<int>(d.levels.size()), tau_max, layer_thickness, per_unit);
  for (auto& p : patches) {
    if (p.thickness.size() && p.thickness.minCoeff() < 0) ++d.intersections;
    printed.add_surface(p.mesh, growth_normals(p));
  }
  d.levels.push_back(record);
  for (auto& p : patches) d.patches.push_back(std::move(p));
}

}  // namespace detail

namespace {

// The planar baseline (Fig. 27): every interval fixed, no Eq. 10 or 11, so every level can
// be built at once (in parallel) before they are measured one by one.
Decomposition decompose_planar(const field::FieldResult& field, const harmonic::SolidClipper& solid,
                               const DecompositionOptions& o) {
  const Eigen::VectorXd height = field.mesh.V.col(2);  // the surface keeps a reference to it
  const contours::FieldSurface surface(field.mesh, height, field.normals);
  std::vector<Build> builds;
  contours::LayerBelow below = contours::base_layer(field.mesh, field.base.l0.data);
  // Level k at k · interval (not accumulated), while at least half an interval below the top:
  // with the interval top / (n + 1), levels 1..n. Accumulated, the rounding let an (n + 1)-th
  // level through at the very top, where the contour of a rounded crest is a sliver a few µm
  // wide (the 0.8 mm fin of tests/data/remesh/fin.off: fill's refinement ran out of memory).
  for (int k = 1; k * o.fixed_interval < surface.delta_max - 0.5 * o.fixed_interval; ++k) {
    Build b;
    b.level = contours::make_level(surface, surface.contour(k * o.fixed_interval), o.fixed_interval, below);
    below = contours::layer_below(b.level.contour, b.level.patches);
    builds.push_back(std::move(b));
  }
  parallel_each(
      builds.size(), [&](std::size_t i) { builds[i].patches = build_level(builds[i].level, solid, o); },
      [&](std::size_t i) { return "planar level " + std::to_string(i); });
  PrintedPart printed(o.grid);
  add_base(printed, field);
  Decomposition d;
  Progress progress("planar layers", static_cast<long>(builds.size()));
  for (Build& b : builds) {
    progress.update(static_cast<long>(d.levels.size()));
    measure(b.patches, printed);
    LevelRecord record;
    record.min_thickness = min_thickness(b.patches);
    record.intersected = record.min_thickness < 0;
    record.delta = b.level.delta;
    record.interval = o.fixed_interval;
    accept(d, printed, record, b.patches, o.fixed_interval, o.tau_max);
  }
  return d;
}


// Decomposition::outside of the final layers (parallel over vertices, reduced in order).
void measure_outside(Decomposition& d, const harmonic::SolidClipper& solid, double tolerance) {
  std::vector<double> distance;
  std::vector<Eigen::Vector3d> where;
  for (const auto& p : d.patches) {
    const std::size_t first = distance.size();
    distance.resize(first + std::size_t(p.mesh.V.rows()));
    tbb::parallel_for(Eigen::Index{0}, p.mesh.V.rows(),
                      [&](Eigen::Index v) { distance[first + std::size_t(v)] = solid.distance_outside(p.mesh.V.row(v)); });
    for (Eigen::Index v = 0; v < p.mesh.V.rows(); ++v) where.push_back(p.mesh.V.row(v).transpose());
  }
  if (distance.empty()) return;
  const auto far = std::max_element(distance.begin(), distance.end());  // the first of equals
  d.outside.max = *far;
  d.outside.worst = where[std::size_t(far - distance.begin())];
  d.outside.beyond_tolerance = std::size_t(std::count_if(distance.begin(), distance.end(), [&](double x) { return x > tolerance; }));
  std::vector<double> sorted = distance;
  const auto k = static_cast<std::ptrdiff_t>(0.99 * double(sorted.size() - 1) + 0.5);
  std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
  d.outside.p99 = sorted[std::size_t(k)];
}

Decomposition decompose_by_method(const field::FieldResult& field, const harmonic::SolidClipper& solid,
                                  const DecompositionOptions& o) {
  if (o.fixed_interval > 0) return decompose_planar(field, solid, o);
  if (o.method == LayerMethod::Volume) return decompose_volume(field, solid, o);
  const contours::FieldSurface surface(field.mesh, field.delta, field.normals);
  PrintedPart printed(o.grid);
  add_base(printed, field);
  contours::LayerBelow below = contours::base_layer(field.mesh, field.base.l0.data);
  Decomposition d;
  double delta = 0;
  SpeculativeBuilds guesses;
  const bool speculate = tbb::this_task_arena::max_concurrency() > 1;
  Progress progress("curved layers", static_cast<long>(surface.delta_max * 1000));
  for (auto step = contours::next_level(surface, delta, below, o.choice); step;) {
    double interval = step->interval;
    LevelRecord record;
    Build b;
    std::shared_ptr<const Following> next;  // of the last build
    // Eq. 11 as a bracketed search: `thin` is the largest interval tried whose layer is
    // thinner than τ_l somewhere, `over` the smallest after which most of the level (its
    // median vertex) is thicker than τ_u: an overshoot. Eq. 11's step from a near-zero or
    // negative minimum (at most four times) compounds, and one patch dipping into printed
    // material sent a whole level 37 mm up, over the ogre's head, or left the horse's neck
    // to one 40 mm layer. Between the two the interval is bisected.
    // Should Eq. 11 give up, the level falls back to the thin build with the most vertices at
    // least τ_l thick (ties: the first), its thinner faces cut away.
    double thin = 0, over = std::numeric_limits<double>::infinity();
    struct Fallback {
      Build build;
      std::shared_ptr<const Following> next;
      double interval = 0;
      long thick = 0;
    };
    std::optional<Fallback> fallback;
    bool reached_top = false, gave_up = false;
    for (int attempt = 0;; ++attempt) {
      std::optional<Build> guessed = attempt == 0 ? guesses.take(delta, interval) : std::nullopt;
      if (guessed)
        b = std::move(*guessed);
      else
        b.level = contours::make_level(surface, surface.contour(delta + interval), interval, below);
      // The next level's first build, on another core, should this one be accepted as it is;
      // only while this one is built here: after a guessed build the next guess would start
      // barely before it is needed (measured on the bunny: no faster, about 7 % more CPU).
      next = std::make_shared<const Following>(following(surface, b.level, o.choice));
      if (speculate && !guessed && next->step)
        guesses.start(b.level.delta, next->step->interval, [&surface, &solid, &o, next, d0 = b.level.delta] {
          return build_at(surface, d0, next->step->interval, next->below, solid, o);
        });
      if (!guessed) b.patches = build_level(b.level, solid, o);
      measure(b.patches, printed);
      record.min_thickness = min_thickness(b.patches);
      if (attempt == 0) record.intersected = record.min_thickness < 0;
      const bool thick_enough = record.min_thickness >= o.tau_min;
      const bool overshoot = thin > 0 && median_thickness(b.patches) > o.tau_max;
      if (thick_enough && !overshoot) break;
      if (attempt == o.max_rectifications) {
        // Out of rebuilds. An overshoot falls back to the thin side of the bracket, whose
        // faces thinner than τ_l are cut below (the next level prints there).
        if (overshoot) {
          b = std::move(fallback->build), next = fallback->next, interval = fallback->interval, gave_up = true;
          record.min_thickness = min_thickness(b.patches);
        }
        break;
      }
      double proposed;
      if (overshoot) {
        over = interval;
        proposed = 0.5 * (thin + over);
      } else {
        thin = interval;
        if (const long thick = thick_vertices(b.patches, o.tau_min); !fallback || thick > fallback->thick)
          fallback = Fallback{b, next, interval, thick};
        // Eq. 11: Δδ' = Δδ · τ_l / τ_min; a layer that dips below what is printed (τ_min <= 0)
        // or nearly touches it grows by at most four times per rebuild, and never past an
        // interval known to overshoot.
        const double factor = record.min_thickness > o.tau_min / 4 ? o.tau_min / record.min_thickness : 4.0;
        proposed = std::isfinite(over) ? std::min(interval * factor, 0.5 * (thin + over)) : interval * factor;
      }
      if (delta + proposed >= surface.delta_max) {
        reached_top = true;
        // The field running across a flat top: the best thin build keeps what it can print
        // (the rim of a top face, where the last layer runs below it).
        if (fallback->thick > 0) {
          b = std::move(fallback->build), next = fallback->next, interval = fallback->interval, gave_up = true;
          record.min_thickness = min_thickness(b.patches);
        }
        break;
      }
      interval = proposed;
      ++record.rectifications;
    }
    // A level that cannot be made thick enough before δ_max and is thinner than τ_l
    // everywhere prints nothing new (the field running across a flat top, whose layers lie
    // on the top face itself): the decomposition ends below it, provided nothing of the part
    // is left above what is printed.
    if (reached_top && !gave_up) {  // thinner than τ_l everywhere
      check_nothing_left(field, field.delta, printed, delta, o.tau_max, "level δ = " + std::to_string(b.level.delta) +
                                                             " is thinner than τ_l everywhere and Eq. 11 reaches δ_max");
      ++d.dropped_top_levels;
      break;
    }
    cut_away(b.patches, record, b.level.delta, gave_up, d, o);
    if (b.patches.empty()) {  // nothing of this level is printed: the next level starts from the same δ
      delta = b.level.delta;
      step = contours::next_level(surface, delta, below, o.choice);
      ++d.empty_levels;
      continue;
    }
    d.passes_outside += passes_outside(b.patches, solid, o.tau_max, o.outside_tolerance);
    record.delta = b.level.delta;
    record.interval = interval;
    below = next->below;
    delta = b.level.delta;
    step = next->step;
    accept(d, printed, record, b.patches, b.level.mean_thickness, o.tau_max);
    progress.update(static_cast<long>(delta * 1000));
  }
  check_nothing_left(field, field.delta, printed, delta, o.tau_max, "no level above δ = " + std::to_string(delta) + " (Eq. 10 reaches δ_max)");
  return d;
}
}  // namespace

Decomposition decompose(const field::FieldResult& field, const harmonic::SolidClipper& solid,
                        const DecompositionOptions& o) {
  Decomposition d = decompose_by_method(field, solid, o);
  measure_outside(d, solid, o.outside_tolerance);
  return d;
}

}  // namespace isolayer::slice
