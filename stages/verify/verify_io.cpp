#include "verify_io.h"

#include "hash.h"
#include "text_file.h"
#include "viewer.h"

namespace isolayer::verify {
namespace {

void write_points(h5::Writer& w, const std::string& group, const Points& p, const std::string& what) {
  h5::RowMatrix<double> at(static_cast<Eigen::Index>(p.at.size()), 3);
  for (std::size_t i = 0; i < p.at.size(); ++i) at.row(static_cast<Eigen::Index>(i)) = p.at[i].transpose();
  w.write_matrix(group + "/points", at, what, "mm");
  w.write(group + "/block", std::vector<std::int64_t>(p.block.begin(), p.block.end()),
          "the ;LAYER: block (row of blocks/) of each point; -1 before the first");
}

}  // namespace

nlohmann::json report(const VerifyResult& r, bool accepted, const std::string& gcode_file) {
  nlohmann::json uncovered = nlohmann::json::array();
  for (const auto& u : r.uncovered)
    uncovered.push_back({{"volume_mm3", u.volume},
                         {"centre_mm", {u.centre.x(), u.centre.y(), u.centre.z()}},
                         {"min_mm", {u.lo.x(), u.lo.y(), u.lo.z()}},
                         {"max_mm", {u.hi.x(), u.hi.y(), u.hi.z()}}});
  return {{"verify",
           {{"gcode", gcode_file},
            {"voxel_mm", r.voxel},
            {"part_volume_mm3", r.part_volume},
            {"deposited_volume_mm3", r.deposited_volume},
            {"volume_ratio", r.volume_ratio},
            {"coverage", r.coverage},
            {"samples", r.samples},
            {"outside_samples", r.outside_samples},
            {"fraction_outside", r.fraction_outside},
            {"unsupported_area_mm2", r.unsupported_area},
            {"unsupported_edges", r.unsupported_edges},
            {"planar_unsupported_area_mm2", r.planar_unsupported_area},
            {"planar_layers", r.planar_layers},
            {"unsupported_limit_mm2", r.unsupported_limit},
            {"collisions", {{"head_moves", r.head_moves}, {"head_poses", r.head_poses}, {"material", r.material_collisions}, {"plate", r.plate_collisions},
                            {"print_moves", r.print_collisions}, {"travel_moves", r.material_collisions + r.plate_collisions - r.print_collisions},
                            {"same_block", r.same_block_collisions}}},
            {"uncovered_regions", uncovered},
            {"failures", r.failures},
            {"verdict", r.passed() ? "pass" : "fail"},
            {"accepted", accepted && !r.passed()}}}};
}

std::string viewer_script(const VerifyResult& r, std::string_view gcode_text) {
  std::vector<CollisionMark> marks;
  for (std::size_t i = 0; i < r.collisions.at.size(); ++i)
    marks.push_back({r.collision_lines.at(i), r.collisions.at[i], r.collision_print.at(i) != 0, r.collision_hit_block.at(i)});
  return viewer_verify_script(gcode_text, marks, r.passed(), r.failures);
}

void write_verify(const std::filesystem::path& output, const VerifyResult& r, const nlohmann::json& report,
                  std::string_view gcode_text, const h5::Provenance& provenance) {
  // The viewer's script first: verify.h5, written last, names it with its hash.
  const std::string script = viewer_script(r, gcode_text);
  write_text_atomically(output.parent_path() / kViewerVerifyScript, script);
  const nlohmann::json side = {{kViewerVerifyScript, hex64(hash_text(script))}};
  h5::Writer w(output, "verify");
  std::vector<std::int64_t> order, patch, pass, count, line, samples, outside, collisions;
  std::vector<double> delta, volume, unsupported;
  for (std::size_t b = 0; b < r.blocks.size(); ++b) {
    const Block& k = r.blocks[b];
    const BlockFigures& f = r.block_figures[b];
    order.push_back(k.mark.order), patch.push_back(k.mark.patch), pass.push_back(k.mark.pass);
    count.push_back(k.mark.pass_count), line.push_back(static_cast<std::int64_t>(k.line)), delta.push_back(k.mark.delta);
    samples.push_back(static_cast<std::int64_t>(f.samples)), outside.push_back(static_cast<std::int64_t>(f.outside));
    collisions.push_back(static_cast<std::int64_t>(f.collisions));
    volume.push_back(k.volume), unsupported.push_back(f.unsupported_area);
  }
  w.write("blocks/order", order, "the ;LAYER: value k of each block of print.gcode, in print order");
  w.write("blocks/patch", patch, "layer patch of each block");
  w.write("blocks/pass", pass, "j of the block's PASS:j/n (Fig. 18)");
  w.write("blocks/pass_count", count, "n of the block's PASS:j/n (Fig. 18)");
  w.write("blocks/delta", delta, "δ* of the block's layer", "mm");
  w.write("blocks/gcode_line", line, "line of the block's ;LAYER: line in print.gcode (1-based)");
  w.write("blocks/samples", samples, "bead samples of the block");
  w.write("blocks/volume", volume, "filament volume the block deposits", "mm^3");
  w.write("blocks/unsupported_area", unsupported, "bead footprint of the block beyond the support Eq. 1 allows (earlier material within HT·τ, inside the HT cone)", "mm^2");
  w.write("blocks/outside", outside, "bead samples of the block whose centre is outside the part");
  w.write("blocks/collisions", collisions, "moves of the block whose swept printhead hits material or the plate");
  write_points(w, "unsupported", r.unsupported, "top edge points of beads without support (each counts the width in from it that no support reaches)");
  write_points(w, "outside", r.outside, "centres of bead samples outside the part");
  write_points(w, "collisions", r.collisions, "where the printhead meets material (a voxel centre) or the tip where it meets the plate");
  w.write("collisions/line", std::vector<std::int64_t>(r.collision_lines.begin(), r.collision_lines.end()),
          "the G*-code line of each colliding move");
  w.write("collisions/print", std::vector<std::int64_t>(r.collision_print.begin(), r.collision_print.end()),
          "1 for a print move, 0 for a travel leg");
  w.write("collisions/hit_block", std::vector<std::int64_t>(r.collision_hit_block.begin(), r.collision_hit_block.end()),
          "the ;LAYER: block that printed the material hit (-1: the plate)");
  h5::RowMatrix<double> centre(static_cast<Eigen::Index>(r.uncovered.size()), 3);
  std::vector<double> uvolume;
  for (std::size_t i = 0; i < r.uncovered.size(); ++i) {
    centre.row(static_cast<Eigen::Index>(i)) = r.uncovered[i].centre.transpose();
    uvolume.push_back(r.uncovered[i].volume);
  }
  w.write_matrix("uncovered/centre", centre, "centroid of each of the largest regions of the interior no bead reaches", "mm");
  w.write("uncovered/volume", uvolume, "volume of each such region", "mm^3");
  w.attribute("", "report", report.dump());
  w.attribute("", h5::kAttrSideFiles, side.dump());
  w.commit(provenance);
}

}  // namespace isolayer::verify
