// isolayer-bench-field MESH [--method heat|exact|height] [--repeat N] [--compare-exact]
//                          [--remesh auto|always|never] [--remesh-edge MM] [--heat-refinements K]:
// times the field stage on one model with the stage's default options and prints one line of
// key=value figures (the times are the median of the repeats, in seconds):
//   read_s      read_solid (read, repair, validate), once
//   remesh_s    faces_needing_remesh + remeshed alone, as compute_field does them inside
//   field_s     compute_field
//   check_s     check_solid alone on the prepared mesh (compute_field checks a remeshed mesh inside remeshed(), by check_remeshed)
//   geodesic_s  the geodesic solve alone on the prepared mesh (sources: the base vertices)
//   peak_rss_mib  getrusage ru_maxrss after these (peak_rss_all_mib: at the very end)
// With --compare-exact, also CGAL exact geodesics on the same prepared mesh (exact_s) and the
// heat method's error against them on the vertices whose exact distance exceeds 1 mm:
// relative mean/max (rel_mean, rel_max), mean signed relative error (rel_bias, < 0: heat is
// short) and absolute mean/max in mm (abs_mean_mm, abs_max_mm).
// When a step fails the line ends with error="..." after the figures measured so far.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "error.h"
#include "field.h"
#include "mesh_io.h"

using namespace isolayer;

namespace {

// Runs f `repeat` times and returns the median wall time in seconds.
double median_seconds(int repeat, const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < repeat; ++i) {
    const auto start = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// Appends printf-formatted text to the output line.
template <class... Args>
void add(std::string& line, const char* format, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, args...);
  line += buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path, method = "heat", remesh = "auto";
  int repeat = 3;
  bool compare_exact = false;
  field::FieldOptions options;  // the stage's defaults: remesh edge = process.step_over_mm = 1 mm
  CLI::App app{"Times the field stage (read, remesh, geodesics) on one model", "isolayer-bench-field"};
  app.add_option("MESH", path, "the solid (STL, OBJ, PLY, OFF)")->required();
  app.add_option("--method", method, "heat | exact | height")->check(CLI::IsMember({"heat", "exact", "height"}));
  app.add_option("--repeat", repeat, "runs of each timed step (the median is printed)")->check(CLI::Range(1, 1000));
  app.add_flag("--compare-exact", compare_exact, "also compute exact geodesics and the heat method's error");
  app.add_option("--remesh", remesh, "auto | always | never")->check(CLI::IsMember({"auto", "always", "never"}));
  app.add_option("--remesh-edge", options.remesh_options.target_edge, "remesh target edge, mm")
      ->check(CLI::PositiveNumber);
  app.add_option("--heat-refinements", options.heat.refinements, "heat method refinement passes")
      ->check(CLI::Range(0, 20));
  app.add_option("--heat-time-factor", options.heat.time_factor, "heat method diffusion time factor (t = factor h^2)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  options.method = field::field_method(method);
  options.remesh = remesh == "auto" ? field::RemeshMode::Auto
                   : remesh == "always" ? field::RemeshMode::Always
                                        : field::RemeshMode::Never;

  std::string line = "model=" + std::filesystem::path(path).filename().string();
  try {
    auto start = std::chrono::steady_clock::now();
    const LoadedMesh loaded = read_solid(path);
    const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    add(line, " faces_in=%td method=%s remesh=%s refinements=%d repeat=%d read_s=%.3f", loaded.mesh.F.rows(),
        method.c_str(), remesh.c_str(), options.heat.refinements, repeat, read_s);

    // The models sit on z = 0 already, so with no rotation, scale or cut compute_field remeshes this very mesh.
    field::RemeshReport report;
    const double remesh_s = median_seconds(repeat, [&] {
      if (options.remesh == field::RemeshMode::Never) return;
      const std::vector<bool> need = field::faces_needing_remesh(loaded.mesh, options.remesh_options);
      report = {};
      if (options.remesh == field::RemeshMode::Always || std::find(need.begin(), need.end(), true) != need.end())
        (void)field::remeshed(loaded.mesh, options.remesh_options, options.remesh == field::RemeshMode::Always, report);
    });
    add(line, " faces_needing=%zu faces_remeshed=%zu remesh_s=%.3f", report.faces_needing, report.faces_remeshed,
        remesh_s);

    field::FieldResult result;
    const double field_s = median_seconds(repeat, [&] { result = field::compute_field(loaded.mesh, options, path); });
    const std::vector<int> sources = field::base_vertices(result.base);
    add(line, " faces=%td vertices=%td sources=%zu field_s=%.3f", result.mesh.F.rows(), result.mesh.V.rows(),
        sources.size(), field_s);

    const double check_s = median_seconds(repeat, [&] {
      if (result.remesh.faces_remeshed > 0) check_solid(result.mesh, path);
    });
    const double geodesic_s = median_seconds(repeat, [&] {
      switch (options.method) {
        case field::FieldMethod::Heat: (void)heat_geodesics(result.mesh, sources, options.heat); break;
        case field::FieldMethod::Exact: (void)field::exact_geodesics(result.mesh, sources); break;
        case field::FieldMethod::Height: break;
      }
    });
    add(line, " check_s=%.3f geodesic_s=%.3f peak_rss_mib=%.1f", check_s, geodesic_s, peak_rss_mib());

    if (compare_exact) {
      const Eigen::VectorXd heat = options.method == field::FieldMethod::Heat
                                       ? result.delta
                                       : heat_geodesics(result.mesh, sources, options.heat);
      start = std::chrono::steady_clock::now();
      const Eigen::VectorXd exact = field::exact_geodesics(result.mesh, sources);
      const double exact_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      double rel_sum = 0, rel_max = 0, bias_sum = 0, abs_sum = 0, abs_max = 0;
      long count = 0;
      for (Eigen::Index i = 0; i < exact.size(); ++i) {
        if (!(exact(i) > 1.0)) continue;
        const double err = std::abs(heat(i) - exact(i));
        rel_sum += err / exact(i);
        bias_sum += (heat(i) - exact(i)) / exact(i);
        rel_max = std::max(rel_max, err / exact(i));
        abs_sum += err;
        abs_max = std::max(abs_max, err);
        ++count;
      }
      const double n = static_cast<double>(std::max(count, 1L));
      add(line, " exact_s=%.3f compared=%ld rel_mean=%.4f rel_max=%.4f rel_bias=%.4f abs_mean_mm=%.4f abs_max_mm=%.4f",
          exact_s, count, rel_sum / n, rel_max, bias_sum / n, abs_sum / n, abs_max);
    }
    add(line, " peak_rss_all_mib=%.1f", peak_rss_mib());
    std::printf("%s\n", line.c_str());
  } catch (const std::exception& e) {
    std::printf("%s error=\"%s\"\n", line.c_str(), e.what());
    std::fprintf(stderr, "isolayer-bench-field: %s\n", e.what());
    return dynamic_cast<const InputError*>(&e) ? kExitBadInput : kExitInternal;
  }
  return kExitOk;
}
