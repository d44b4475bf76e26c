#include "report.h"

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

void write_report(const std::filesystem::path& path, const nlohmann::json& report) {
  auto temp = path;
  temp += ".tmp";
  {
    std::ofstream out(temp);
    out << report.dump(2) << "\n";
    if (!out) throw std::runtime_error(temp.string() + ": cannot be written");
  }
  std::filesystem::rename(temp, path);
}

}  // namespace isolayer::run
