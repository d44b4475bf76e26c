#include "viewer.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "hash.h"
#include "text_file.h"

namespace isolayer {
namespace {

constexpr std::string_view kPlaceholder = "/*ISOLAYER_GCODE*/\"\"";
constexpr std::string_view kPlanPlaceholder = "/*ISOLAYER_PLAN*/null";

// JSON as a JavaScript literal that cannot close the <script> element it sits in: JSON's
// escaping, plus every '<' as \u003c (so no "</script>" survives). Bytes that are not UTF-8
// become U+FFFD rather than failing the page.
std::string script_literal(const nlohmann::json& value) {
  const std::string json = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(json.size() + json.size() / 16);
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

// The name by which the page and the verifier's script match a G*-code text.
std::string gcode_hash(std::string_view gcode_text) { return hex64(hash_text(gcode_text)); }

// `page` with its one `placeholder` replaced by `text`.
std::string replaced(std::string_view page, std::string_view placeholder, std::string_view text) {
  const auto at = page.find(placeholder);
  if (at == std::string_view::npos) throw std::logic_error("the viewer template has no " + std::string(placeholder) + " placeholder");
  std::string out;
  out.reserve(page.size() - placeholder.size() + text.size());
  out.append(page.substr(0, at)).append(text).append(page.substr(at + placeholder.size()));
  return out;
}

}  // namespace

std::string viewer_html(std::string_view gcode_text, const ViewerPlan& plan) {
  nlohmann::json lines = nlohmann::json::array(), angles = nlohmann::json::array();
  for (const ClearanceMark& m : plan.clearance) {
    lines.push_back(m.line);
    angles.push_back(m.angle);
  }
  const nlohmann::json p = {{"gcode_hash", gcode_hash(gcode_text)},
                            {"layers_method", plan.layers_method},
                            {"verify_script", kViewerVerifyScript},
                            {"clearance", {{"checked", plan.clearance_checked}, {"lines", lines}, {"angles", angles}}}};
  // The plan's placeholder comes after the G*-code's in the page: replaced first, neither text
  // can hold the placeholder found next.
  const std::string page = replaced(viewer_template(), kPlanPlaceholder, script_literal(p));
  return replaced(page, kPlaceholder, script_literal(std::string(gcode_text)));
}

void write_viewer(const std::string& gcode_text, const std::filesystem::path& html, const ViewerPlan& plan) {
  write_text_atomically(html, viewer_html(gcode_text, plan));
}

std::string viewer_verify_script(std::string_view gcode_text, const std::vector<CollisionMark>& collisions, bool passed,
                                 const std::vector<std::string>& failures) {
  nlohmann::json line = nlohmann::json::array(), point = nlohmann::json::array(), print = nlohmann::json::array(),
                 hit_block = nlohmann::json::array();
  for (const CollisionMark& c : collisions) {
    line.push_back(c.line);
    point.push_back({c.point.x(), c.point.y(), c.point.z()});
    print.push_back(c.print ? 1 : 0);
    hit_block.push_back(c.hit_block);
  }
  const nlohmann::json v = {{"gcode_hash", gcode_hash(gcode_text)},
                            {"passed", passed},
                            {"failures", failures},
                            {"collisions", {{"line", line}, {"point", point}, {"print", print}, {"hit_block", hit_block}}}};
  return "// isolayer verify: the findings print.html shows beside the G*-code they judged\nwindow.ISOLAYER_VERIFY = " +
         script_literal(v) + ";\n";
}

}  // namespace isolayer
