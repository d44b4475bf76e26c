#include "report.h"

#include "text_file.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "h5file.h"

namespace isolayer::run {

void merge_report(nlohmann::json& report, const nlohmann::json& fragment) {
  if (!fragment.is_object()) return;
  for (const auto& [key, value] : fragment.items()) {
    if (value.is_object() && report.contains(key) && report[key].is_object())
      merge_report(report[key], value);
    else
      report[key] = value;
  }
}

nlohmann::json report_fragment(const std::filesystem::path& artefact) {
  const h5::Reader r(artefact);
  const auto text = r.string_attribute("", "report");
  if (!text) return nlohmann::json::object();
  return nlohmann::json::parse(*text);
}

namespace {

std::string number(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string percent(const nlohmann::json& j) { return number(100 * j.value("fraction_above", 0.0), 2) + " %"; }

std::string duration(double seconds) {
  const long minutes = std::lround(seconds / 60);
  return minutes >= 60 ? std::to_string(minutes / 60) + " h " + std::to_string(minutes % 60) + " min"
                       : std::to_string(minutes) + " min";
}

// The value at a /-separated path, or null.
const nlohmann::json& at(const nlohmann::json& j, const std::string& path) {
  static const nlohmann::json none;
  const nlohmann::json::json_pointer p("/" + path);
  return j.contains(p) ? j.at(p) : none;
}

}  // namespace

std::vector<std::string> summary_lines(const nlohmann::json& r) {
  std::vector<std::string> lines;
  if (const auto& l = at(r, "layers"); l.is_object()) {
    const auto& t = at(l, "thickness_mm");
    lines.push_back("layers: " + l.value("count", nlohmann::json(0)).dump() +
                    (t.is_object() ? ", thickness " + number(t.value("min", 0.0), 2) + " / " + number(t.value("median", 0.0), 2) +
                                         " / " + number(t.value("max", 0.0), 2) + " mm (min / median / max)"
                                   : std::string()));
    // Said as a warning: part of the part is not printed, below a bead's resolution (slice).
    if (const auto& thin = at(l, "too_thin"); thin.is_object() && thin.value("vertices", 0) > 0) {
      const auto& w = at(thin, "worst");
      lines.push_back("warning: " + thin["vertices"].dump() + " vertices of the part lie in features thinner than a voxel and a " +
                      "bead and are not printed, up to " + number(thin.value("max_distance_mm", 0.0), 2) +
                      " mm from everything printed (the farthest at (" +
                      (w.is_array() && w.size() == 3
                           ? number(w[0].get<double>(), 1) + ", " + number(w[1].get<double>(), 1) + ", " + number(w[2].get<double>(), 1)
                           : std::string("?")) +
                      ")): layers.too_thin in report.json");
    }
  }
  if (const auto& h = at(r, "ht"); h.is_object() && h.contains("curved")) {
    std::string s = "HT > " + number(h.value("threshold", 0.0), 2) + ": curved " + percent(h["curved"]) + " of boundary points (p99 " +
                    number(h["curved"].value("p99", 0.0), 2) + ")";
    if (h.contains("planar"))
      s += ", planar " + percent(h["planar"]) + " (p99 " + number(h["planar"].value("p99", 0.0), 2) + ")";
    lines.push_back(s);
    // Said plainly: the point of curved layers is to beat planar ones on HT (Fig. 27).
    if (h.contains("planar") && h["curved"].value("fraction_above", 0.0) >= h["planar"].value("fraction_above", 0.0) &&
        h["curved"].value("fraction_above", 0.0) > 0)
      lines.push_back("warning: these curved layers are no better than planar ones by HT (" + percent(h["curved"]) +
                      " of boundary points above " + number(h.value("threshold", 0.0), 2) + " against " +
                      percent(h["planar"]) + ")" +
                      (at(r, "layers").is_object() && at(r, "layers").value("method", std::string()) == "volume"
                           ? std::string()
                           : std::string("; slice.layers=volume may do better")));
  }
  if (const auto& p = at(r, "path"); p.is_object()) {
    lines.push_back("path: " + number(p.value("length_mm", 0.0), 0) + " mm, " + p.value("points", nlohmann::json(0)).dump() +
                    " points, " + p.value("passes", nlohmann::json(0)).dump() + " passes");
    // What the head clearance did to the paper's axes, the relaxed ones said plainly: their beads
    // overhang more than the HT threshold allows about q' -> q (the verifier judges them).
    if (const auto& c = at(p, "clearance"); c.is_object() && c.value("enabled", false))
      lines.push_back("head clearance: " + c.value("axes_changed", nlohmann::json(0)).dump() + " of " +
                      c.value("points_checked", nlohmann::json(0)).dump() + " axes turned (largest " +
                      number(c.value("max_axis_change_deg", 0.0), 1) + "°), " + c.value("relaxed", nlohmann::json(0)).dump() +
                      " beyond the HT cone (up to " + number(c.value("max_off_support_deg", 0.0), 1) + "° from q' -> q), " +
                      c.value("unresolved", nlohmann::json(0)).dump() + " unresolved");
    // Warned of where they add up to a bead's square footprint (s_d², path's own rule).
    if (const auto& n = at(p, "narrow_patches"); n.is_object() && n.value("warn", false))
      lines.push_back("warning: " + n["count"].dump() + " layer patches narrower than one bead are not printed (" +
                      number(n.value("area_mm2", 0.0), 1) + " mm²; the largest " +
                      number(at(n, "largest/area_mm2").is_number() ? at(n, "largest/area_mm2").get<double>() : 0.0, 1) +
                      " mm² at layer " + at(n, "largest/layer").dump() + "): path.narrow_patches in report.json");
  }
  if (const auto& g = at(r, "gcode"); g.is_object()) {
    lines.push_back("filament: " + number(g.value("filament_mm", 0.0) / 1000, 2) + " m (" +
                    number(g.value("extruded_volume_mm3", 0.0) / 1000, 1) + " cm³); estimated print time " +
                    duration(g.value("estimated_time_s", 0.0)) + "; " + g.value("file", std::string()));
  }
  if (const auto& v = at(r, "verify"); v.is_object()) {
    const auto& c = v.value("collisions", nlohmann::json::object());
    lines.push_back("verify: volume " + number(100 * v.value("volume_ratio", 0.0), 1) + " % of the part, coverage " +
                    number(100 * v.value("coverage", 0.0), 1) + " %, outside " +
                    number(100 * v.value("fraction_outside", 0.0), 2) + " %, unsupported " +
                    number(v.value("unsupported_area_mm2", 0.0), 0) + " mm² (planar " +
                    number(v.value("planar_unsupported_area_mm2", 0.0), 0) + "), collisions " +
                    std::to_string(c.value("material", 0) + c.value("plate", 0)) + ": " +
                    v.value("verdict", std::string("?")) + (v.value("accepted", false) ? " (accepted)" : ""));
  }
  return lines;
}

std::optional<std::string> plan_rejection(const nlohmann::json& r, const std::filesystem::path& dir) {
  const auto& v = at(r, "verify");
  if (!v.is_object() || v.value("verdict", std::string()) != "fail" || v.value("accepted", false)) {
    // The path's points that no supported axis keeps the head clear of, and post's travels
    // that found no clear route (the collision key of path.h5 and post.h5).
    const auto& c = at(r, "collision");
    if (!c.is_object() || c.value("unresolved", std::size_t{0}) == 0 || c.value("accepted", false)) return std::nullopt;
    const std::size_t travels = c.value("travels_unresolved", std::size_t{0});
    return (dir / (travels ? "post.h5" : "path.h5")).string() + ": the head cannot be kept clear at " +
           std::to_string(c.value("unresolved", std::size_t{0}) - travels) + " points and on " + std::to_string(travels) +
           " travels: do not print it (machine.accept_collisions=true keeps it anyway): path.clearance.unresolved_points "
           "and gcode.travel.unresolved_travels in report.json";
  }
  std::string why;
  bool unsupported = false;
  for (const auto& f : v.value("failures", nlohmann::json::array())) {
    why += "\n  - " + f.get<std::string>();
    unsupported = unsupported || f.get<std::string>().starts_with("unsupported");
  }
  // What a user can do about it: surface layers that leave overhangs have the volume field's
  // layers, supported by construction (issue 16), as the other choice.
  const auto& l = at(r, "layers");
  if (unsupported && l.is_object() && l.value("method", std::string()) == "surface")
    why += "\n  the paper's surface layers leave these overhangs: --set slice.layers=volume builds layers from the "
           "distance inside the solid, supported by construction";
  return (dir / v.value("gcode", std::string("print.gcode"))).string() +
         " fails verification: do not print it (verify.accept=true keeps it anyway):" + why;
}

void write_report(const std::filesystem::path& path, const nlohmann::json& report) {
  write_text_atomically(path, report.dump(2) + "\n");
}

}  // namespace isolayer::run
