#include "slice_io.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "error.h"
#include "patch_meshes.h"
#include "xdmf.h"

namespace isolayer::slice {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

std::vector<double> all_ht(const Decomposition& d) {
  std::vector<double> h;
  for (const auto& p : d.patches) h.insert(h.end(), p.ht.data(), p.ht.data() + p.ht.size());
  return h;
}

nlohmann::json ht_summary(const Decomposition& d, double threshold) {
  const auto h = all_ht(d);
  const double above = static_cast<double>(std::count_if(h.begin(), h.end(), [&](double x) { return x > threshold; }));
  return {{"max", h.empty() ? 0.0 : *std::max_element(h.begin(), h.end())},
          {"p99", quantile(h, 0.99)},
          {"fraction_above", h.empty() ? 0.0 : above / static_cast<double>(h.size())},
          {"points", h.size()}};
}

nlohmann::json slice_report(const Decomposition& c, const Decomposition& p, double threshold) {
  std::vector<double> t;
  int rect = 0;
  for (const auto& l : c.patches) t.insert(t.end(), l.thickness.data(), l.thickness.data() + l.thickness.size());
  for (const auto& l : c.levels) rect += l.rectifications;
  nlohmann::json j;
  j["layers"] = {{"count", c.levels.size()},
                 {"patches", c.patches.size()},
                 {"thickness_mm",
                  {{"min", quantile(t, 0)}, {"p01", quantile(t, 0.01)}, {"median", quantile(t, 0.5)}, {"p99", quantile(t, 0.99)}, {"max", quantile(t, 1)}}},
                 {"intersections", c.intersections},
                 {"dropped_top_levels", c.dropped_top_levels},
                 {"trimmed_patches", c.trimmed_patches},
                 {"trimmed_faces", c.trimmed_faces},
                 {"thin_faces_left", c.thin_faces_left},
                 {"thin_patches_left", c.thin_patches_left},
                 {"empty_levels", c.empty_levels},
                 {"passes_outside", c.passes_outside},
                 {"rectifications", rect}};
  j["layers"]["outside_mm"] = {{"max", c.outside.max},
                               {"p99", c.outside.p99},
                               {"worst", {c.outside.worst.x(), c.outside.worst.y(), c.outside.worst.z()}},
                               {"beyond_tolerance", c.outside.beyond_tolerance}};
  j["layers"]["method"] = c.method == LayerMethod::Volume ? "volume" : "surface";
  j["layers"]["too_thin"] = {{"vertices", c.too_thin.vertices},
                             {"max_distance_mm", c.too_thin.max_distance},
                             {"worst", {c.too_thin.worst.x(), c.too_thin.worst.y(), c.too_thin.worst.z()}}};
  if (c.method == LayerMethod::Volume)
    j["volume_field"] = {{"voxel_mm", c.volume.voxel},
                         {"top_mm", c.volume.top},
                         {"rise", c.volume.rise},
                         {"inside_voxels", c.volume.inside_nodes},
                         {"seed_voxels", c.volume.seed_nodes},
                         {"unreached_voxels", c.volume.unreached_nodes}};
  j["ht"] = {{"threshold", threshold}, {"curved", ht_summary(c, threshold)}, {"planar", ht_summary(p, threshold)}};
  j["ht"]["planar"]["layer_count"] = p.levels.size();
  return j;
}

// One decomposition as datasets under `group`.
void write_decomposition(h5::Writer& w, const std::string& g, const Decomposition& d, bool full) {
  std::vector<double> thickness, support, ht, delta, level_delta, level_interval, level_min, vertex_delta;
  std::vector<std::int64_t> h_off{0}, order, passes, boundary, clipped, rect, inter, vertex_order;
  PatchMeshes meshes;
  for (const auto& p : d.patches) {
    meshes.append(p.mesh);
    for (Eigen::Index v = 0; v < p.mesh.V.rows(); ++v) {
      thickness.push_back(p.thickness(v));
      support.insert(support.end(), {p.support(v, 0), p.support(v, 1), p.support(v, 2)});
      passes.push_back(p.passes[static_cast<std::size_t>(v)]);
      boundary.push_back(p.on_boundary[static_cast<std::size_t>(v)]);
      vertex_delta.push_back(p.delta);
      vertex_order.push_back(p.order);
    }
    ht.insert(ht.end(), p.ht.data(), p.ht.data() + p.ht.size());
    h_off.push_back(static_cast<std::int64_t>(ht.size()));
    order.push_back(p.order);
    delta.push_back(p.delta);
    clipped.push_back(p.clipped);
  }
  for (const auto& l : d.levels) {
    level_delta.push_back(l.delta);
    level_interval.push_back(l.interval);
    level_min.push_back(l.min_thickness);
    rect.push_back(l.rectifications);
    inter.push_back(l.intersected);
  }
  w.write(g + "/levels/delta", level_delta, "iso-level of each print position", "mm");
  w.write(g + "/levels/interval", level_interval, "final Δδ from the level below", "mm");
  w.write(g + "/levels/min_thickness", level_min, "smallest vertex thickness of the level's layers", "mm");
  w.write(g + "/levels/rectifications", rect, "Eq. 11 rebuilds the level took");
  w.write(g + "/levels/intersected", inter, "1 where the first build dipped into printed material (Fig. 11)");
  w.write(g + "/patches/order", order, "print order position (patches of one level share it)");
  w.write(g + "/patches/delta", delta, "level of each layer patch", "mm");
  w.write(g + "/patches/clipped", clipped, "1 where the layer left the part and was clipped");
  w.write_csr(g + "/ht", ht, 1, h_off, "HT ratio (Eq. 1) at each boundary vertex, patch by patch");
  if (!full) return;
  const std::uint64_t nv = meshes.vertex_count();
  meshes.write(w, g + "/mesh", "layer");
  w.write(g + "/mesh/thickness", std::span<const double>(thickness), {nv}, "signed distance to what was printed before", "mm");
  w.write(g + "/mesh/support", std::span<const double>(support), {nv, 3},
          "each vertex's supporting point q': the closest point of what was printed before (Fig. 14)", "mm");
  w.write(g + "/mesh/passes", std::span<const std::int64_t>(passes), {nv}, "sub-layer passes needed (Fig. 18)");
  w.write(g + "/mesh/on_boundary", std::span<const std::int64_t>(boundary), {nv}, "1 for boundary vertices");
  w.write("view/vertex_delta", vertex_delta, "level δ of each vertex's layer patch (for viewers)", "mm");
  w.write("view/vertex_order", vertex_order, "print order position of each vertex's layer patch (for viewers)");
}

}  // namespace

void write_slice(const std::filesystem::path& path, const Decomposition& curved, const Decomposition& planar,
                 double threshold, const h5::Provenance& prov) {
  h5::Writer w(path, "slice");
  write_decomposition(w, "curved", curved, true);
  write_decomposition(w, "planar", planar, false);
  w.attribute("", "report", slice_report(curved, planar, threshold).dump());
  w.attribute("", "layers_method", curved.method == LayerMethod::Volume ? "volume" : "surface");
  std::uint64_t nv = 0, nf = 0;
  for (const auto& p : curved.patches) {
    nv += static_cast<std::uint64_t>(p.mesh.V.rows());
    nf += static_cast<std::uint64_t>(p.mesh.F.rows());
  }
  xdmf::write_sidecar(path, {{"layers", "Triangle", "view/faces", nf, 3, "curved/mesh/vertices/data", nv, 3,
                              {{"thickness", "curved/mesh/thickness", false, 1, nv},
                               {"passes", "curved/mesh/passes", false, 1, nv, true},
                               {"delta", "view/vertex_delta", false, 1, nv},
                               {"order", "view/vertex_order", false, 1, nv, true}}}});
  w.commit(prov);
}

SliceLayers read_slice_layers(const std::filesystem::path& path) {
  h5::Reader r(path);
  r.validate("slice", h5::Checksums::when_read);  // what is read is verified as it is read
  const auto order = r.read_ints("curved/patches/order").data;
  auto meshes = read_patch_meshes(r, "curved/mesh", order.size());
  const auto& v_off = meshes.vertex_offsets;
  SliceLayers layers;
  // The schema requires the attribute (validate above); a file without it is refused there,
  // and a value other than the two methods here, naming the file.
  const std::optional<std::string> method = r.string_attribute("", "layers_method");
  if (!method || (*method != "surface" && *method != "volume"))
    throw InputError(path.string() + ": attribute layers_method is " + (method ? "\"" + *method + "\"" : std::string("missing")) +
                     ", not \"surface\" or \"volume\"");
  layers.method = *method;
  layers.delta = r.read_doubles("curved/patches/delta").data;
  r.check_rows("curved/patches/delta", layers.delta.size(), order.size(), "curved/patches/order");
  layers.meshes = std::move(meshes.meshes);
  const auto support = r.read_matrix<double>("curved/mesh/support");
  const auto boundary = r.read_ints("curved/mesh/on_boundary").data;
  r.check_rows("curved/mesh/support", support.rows(), v_off.back(), "curved/mesh/vertices/data");
  r.check_rows("curved/mesh/on_boundary", boundary.size(), v_off.back(), "curved/mesh/vertices/data");
  for (std::size_t i = 0; i < order.size(); ++i) {
    layers.order.push_back(static_cast<int>(order[i]));
    const auto n = v_off[i + 1] - v_off[i];
    layers.support.push_back(support.middleRows(v_off[i], n));
    layers.on_boundary.emplace_back(boundary.begin() + v_off[i], boundary.begin() + v_off[i + 1]);
  }
  return layers;
}

}  // namespace isolayer::slice
