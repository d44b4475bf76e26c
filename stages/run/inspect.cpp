#include "inspect.h"

#include <cstdio>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "error.h"
#include "h5file.h"
#include "runner.h"
#include "xdmf.h"

namespace isolayer::run {
namespace {

using nlohmann::json;

// Root attributes that say who made the file; shown together as its provenance.
const std::vector<std::string> kProvenanceKeys = {h5::kAttrStage,      h5::kAttrToolVersion, h5::kAttrBuild,
                                                  h5::kAttrCreated,    h5::kAttrInputsHash,  h5::kAttrParamsHash,
                                                  h5::kAttrContentHash};

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string value_text(const json& v);

std::string joined(const json& array) {
  std::string t;
  for (const auto& e : array) t += (t.empty() ? "" : ", ") + value_text(e);
  return t;
}

std::string value_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return number_text(v.get<double>());
  if (v.is_array()) {
    std::string t = "[";  // (appended, not "[" + ...: GCC 12 warns falsely of overlapping copies)
    t += joined(v);
    return t += "]";
  }
  return v.dump();
}

std::string size_text(std::uintmax_t bytes) {
  char buf[32];
  if (bytes < 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.1f KiB", static_cast<double>(bytes) / 1024);
  else
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

// "a.b.c" -> value for every leaf of the report fragment, in its order.
void flatten(const json& j, const std::string& prefix, std::vector<std::pair<std::string, json>>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  } else {
    out.emplace_back(prefix, j);
  }
}

std::string group_of(const std::string& dataset) {
  const auto slash = dataset.rfind('/');
  return slash == std::string::npos ? "" : dataset.substr(0, slash);
}

json dataset_entries(const h5::Reader& r) {
  json all = json::array();
  for (const auto& d : r.datasets())
    all.push_back({{"path", d.path}, {"dtype", std::string(h5::dtype_name(d.dtype))}, {"shape", d.shape}, {"unit", d.unit},
                   {"description", d.description}});
  return all;
}

json sidecar_entry(const std::filesystem::path& file) {
  const auto path = xdmf::sidecar_path(file);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return {{"file", nullptr}};
  try {
    const xdmf::SidecarCheck c = xdmf::check_sidecar(file);
    return {{"file", path.filename().string()}, {"grids", c.grids}, {"items", c.items}, {"problems", c.problems}};
  } catch (const InputError& e) {
    return {{"file", path.filename().string()}, {"problems", {e.what()}}};
  }
}

// Fills provenance, params, report and the other attributes from the root attributes.
void root_attributes(const h5::Reader& r, json& j) {
  const std::set<std::string> provenance(kProvenanceKeys.begin(), kProvenanceKeys.end());
  j["provenance"] = json::object();
  j["attributes"] = json::object();
  for (const auto& [name, value] : r.attributes("")) {
    if (provenance.count(name)) {
      j["provenance"][name] = value;
    } else if (name == h5::kAttrParams) {
      json lines = json::array();
      std::istringstream in(value);
      for (std::string line; std::getline(in, line);)
        if (!line.empty()) lines.push_back(line);
      j["params"] = lines;
    } else if (name == "report") {
      try {
        j["report"] = json::parse(value);
      } catch (const json::exception&) {
        j["report_problem"] = "the report attribute is not JSON";
      }
    } else if (name != h5::kAttrArtefact) {
      j["attributes"][name] = value;
    }
  }
}

std::string stage_state_text(const json& s) {
  const std::string state = s["state"];
  std::string t = state == "missing" ? "not run yet"
                  : state == "fresh" ? "done, up to date"
                                     : "stale: " + s["reason"].get<std::string>();
  if (!s["inputs_checked"].get<bool>()) t += " (the mesh not checked: pass --mesh MESH)";
  if (state == "fresh" && !s["waits_on"].empty()) t += ", but " + joined(s["waits_on"]) + " before it will run again";
  return t;
}

// What slice.h5's layers_method means (slice.layers).
std::string layers_method_text(const json& method) {
  const std::string m = method.get<std::string>();
  if (m == "surface") return "surface (the paper's harmonic layers on the surface field's level loops)";
  if (m == "volume") return "volume (iso-surfaces of the geodesic distance from the base inside the solid)";
  return m;
}

}  // namespace

json inspect_artefact(const std::filesystem::path& file) {
  const h5::Reader r(file);
  const auto artefact = r.string_attribute("", h5::kAttrArtefact);
  if (!artefact) throw InputError(file.string() + ": not an isolayer artefact (no '" + h5::kAttrArtefact + "' attribute)");
  json j;
  j["file"] = file.string();
  j["artefact"] = *artefact;
  j["bytes"] = std::filesystem::file_size(file);
  try {
    r.validate(*artefact);
    j["valid"] = true;
  } catch (const InputError& e) {
    j["valid"] = false;
    j["problem"] = e.what();
  } catch (const std::out_of_range&) {
    j["valid"] = false;
    j["problem"] = "no schema for artefact '" + *artefact + "' in this build";
  }
  root_attributes(r, j);
  if (const auto method = r.string_attribute("", "layers_method")) j["layers_method"] = *method;
  try {
    j["datasets"] = dataset_entries(r);
  } catch (const InputError& e) {  // a dataset neither float64 nor int64: not written by isolayer
    j["datasets"] = json::array();
    j["valid"] = false;
    j["problem"] = e.what();
  }
  std::map<std::string, int> groups;
  for (const auto& d : j["datasets"]) ++groups[group_of(d["path"])];
  j["groups"] = groups;
  j["sidecar"] = sidecar_entry(file);
  return j;
}

json inspect_run_dir(const RunOptions& o) {
  std::error_code ec;
  if (!std::filesystem::is_directory(o.out_dir, ec))
    throw InputError(o.out_dir.string() + (std::filesystem::exists(o.out_dir, ec) ? ": is not a directory" : ": no such file or directory"));
  if (!o.mesh.empty() && !std::filesystem::is_regular_file(o.mesh, ec))
    throw InputError(o.mesh.string() + (std::filesystem::exists(o.mesh, ec) ? ": is not a regular file" : ": no such file"));
  json j;
  j["dir"] = o.out_dir.string();
  j["pipeline"] = o.pipeline.empty() ? std::string("built-in default") : o.pipeline.string();
  j["mesh"] = o.mesh.empty() ? json(nullptr) : json(o.mesh.string());
  std::set<std::string> stale, stage_files;
  j["stages"] = json::array();
  for (const StageStatus& s : pipeline_status(o)) {
    json e = {{"stage", s.stage}, {"output", s.output.filename().string()}, {"inputs_checked", s.inputs_checked}};
    const bool exists = std::filesystem::exists(s.output, ec);
    e["state"] = !exists ? "missing" : s.stale ? "stale" : "fresh";
    e["reason"] = s.stale ? json(*s.stale) : json(nullptr);
    if (exists) e["bytes"] = std::filesystem::file_size(s.output, ec);
    if (exists && s.stage == "slice") try {
        if (const auto method = h5::Reader(s.output).string_attribute("", "layers_method")) e["layers_method"] = *method;
      } catch (const InputError&) {  // an unreadable file: its state says so
      }
    // Up to date against its inputs as they are, it still reruns if a stale input changes.
    json waits = json::array();
    for (const auto& in : s.inputs)
      if (stale.count(in)) waits.push_back(in);
    e["waits_on"] = waits;
    if (s.stale || !waits.empty()) stale.insert(s.stage);
    stage_files.insert(s.output.filename().string());
    j["stages"].push_back(e);
  }
  std::set<std::string> files, temporaries;
  for (const auto& f : std::filesystem::directory_iterator(o.out_dir, ec)) {
    const std::string name = f.path().filename().string();
    if (name.find(".tmp-") != std::string::npos || name.ends_with(".tmp"))
      temporaries.insert(name);
    else if (!stage_files.count(name))
      files.insert(name);
  }
  j["files"] = files;
  j["temporaries"] = temporaries;
  return j;
}

std::string artefact_text(const json& j) {
  std::ostringstream s;
  s << j["file"].get<std::string>() << ": " << j["artefact"].get<std::string>() << " artefact, "
    << size_text(j["bytes"].get<std::uintmax_t>()) << ", "
    << (j["valid"].get<bool>() ? "passes its schema and checksums" : "INVALID: " + j["problem"].get<std::string>()) << "\n";
  const json& p = j["provenance"];
  const auto get = [&](const char* k) { return p.contains(k) ? p[k].get<std::string>() : std::string("?"); };
  s << "made by     isolayer-" << get(h5::kAttrStage) << " " << get(h5::kAttrToolVersion) << " (build "
    << get(h5::kAttrBuild) << ") at " << get(h5::kAttrCreated) << "\n";
  s << "hashes      inputs " << get(h5::kAttrInputsHash) << ", parameters " << get(h5::kAttrParamsHash) << ", content "
    << get(h5::kAttrContentHash) << "\n";
  if (j.contains("layers_method")) s << "layers      " << layers_method_text(j["layers_method"]) << "\n";
  if (j.contains("report")) {
    s << "\nkey figures\n";
    std::vector<std::pair<std::string, json>> leaves;
    flatten(j["report"], "", leaves);
    for (const auto& [k, v] : leaves) s << "  " << k << " = " << value_text(v) << "\n";
  }
  s << "\ndatasets (" << j["datasets"].size() << " in " << j["groups"].size() << " groups)\n";
  std::map<std::string, std::vector<const json*>> by_group;
  for (const auto& d : j["datasets"]) by_group[group_of(d["path"])].push_back(&d);
  for (const auto& [group, members] : by_group) {
    s << "  " << (group.empty() ? "/" : group + "/") << "\n";
    for (const json* d : members) {
      std::string shape;
      for (const auto& n : (*d)["shape"]) shape += (shape.empty() ? "" : " x ") + std::to_string(n.get<std::uint64_t>());
      const std::string path = (*d)["path"];
      char line[200];
      std::snprintf(line, sizeof line, "    %-16s %-7s %-13s %-3s ", path.substr(group.empty() ? 0 : group.size() + 1).c_str(),
                    (*d)["dtype"].get<std::string>().c_str(), ("[" + shape + "]").c_str(),
                    (*d)["unit"].get<std::string>().c_str());
      s << line << (*d)["description"].get<std::string>() << "\n";
    }
  }
  if (j.contains("params")) {
    s << "\nparameters in force\n";
    for (const auto& l : j["params"]) s << "  " << l.get<std::string>() << "\n";
  }
  if (!j["attributes"].empty()) {
    s << "\nother attributes\n";
    for (const auto& [k, v] : j["attributes"].items()) s << "  " << k << " = " << v.get<std::string>() << "\n";
  }
  const json& x = j["sidecar"];
  if (x["file"].is_null()) {
    s << "\nno XDMF sidecar\n";
  } else {
    s << "\nsidecar     " << x["file"].get<std::string>();
    if (x.contains("grids")) s << ": " << x["grids"] << " grid(s), " << x["items"] << " data items";
    if (x["problems"].empty()) s << ", every one present with the stated shape";
    s << "\n";
    for (const auto& pr : x["problems"]) s << "  PROBLEM: " << pr.get<std::string>() << "\n";
  }
  return s.str();
}

std::string run_dir_text(const json& j) {
  std::ostringstream s;
  s << j["dir"].get<std::string>() << ": run directory, pipeline " << j["pipeline"].get<std::string>() << "\n";
  for (const auto& st : j["stages"]) {
    char line[64];
    std::snprintf(line, sizeof line, "  %-10s %-12s ", st["stage"].get<std::string>().c_str(),
                  st["output"].get<std::string>().c_str());
    s << line << stage_state_text(st);
    if (st.contains("layers_method")) s << "; layers: " << layers_method_text(st["layers_method"]);
    s << "\n";
  }
  if (!j["files"].empty()) s << "other files: " << joined(j["files"]) << "\n";
  if (!j["temporaries"].empty()) s << "left by a killed stage (the next run removes them): " << joined(j["temporaries"]) << "\n";
  return s.str();
}

int inspect_main(const std::filesystem::path& target, RunOptions o, bool as_json) {
  return exit_status_of([&] {
    std::error_code ec;
    json j;
    if (std::filesystem::is_directory(target, ec)) {
      o.out_dir = target;
      j = inspect_run_dir(o);
      std::cout << (as_json ? j.dump(2) + "\n" : run_dir_text(j));
    } else {
      j = inspect_artefact(target);
      std::cout << (as_json ? j.dump(2) + "\n" : artefact_text(j));
    }
    return kExitOk;
  });
}

}  // namespace isolayer::run
