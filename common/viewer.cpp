#include "viewer.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "text_file.h"

namespace isolayer {
namespace {

constexpr std::string_view kPlaceholder = "/*ISOLAYER_GCODE*/\"\"";

// The text as a JavaScript string literal that cannot close the <script> element it sits
// in: JSON's escaping, plus every '<' as \u003c (so no "</script>" survives). Bytes that are
// not UTF-8 become U+FFFD rather than failing the page.
std::string script_string(std::string_view text) {
  const std::string json = nlohmann::json(std::string(text)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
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

}  // namespace

std::string viewer_html(std::string_view gcode_text) {
  const std::string_view page = viewer_template();
  const auto at = page.find(kPlaceholder);
  if (at == std::string_view::npos) throw std::logic_error("the viewer template has no G*-code placeholder");
  std::string html;
  html.reserve(page.size() + gcode_text.size() + gcode_text.size() / 16);
  html.append(page.substr(0, at)).append(script_string(gcode_text)).append(page.substr(at + kPlaceholder.size()));
  return html;
}

void write_viewer(const std::string& gcode_text, const std::filesystem::path& html) {
  write_text_atomically(html, viewer_html(gcode_text));
}

}  // namespace isolayer
