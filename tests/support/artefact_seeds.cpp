#include "artefact_seeds.h"

#include <algorithm>

#include "embedded.h"
#include "h5file.h"
#include "schema.h"

namespace isolayer::test {

std::vector<std::string> schema_names() {
  std::vector<std::string> names;
  for (const auto& f : embedded::files()) {
    const std::string n(f.name);
    if (n.ends_with(".json")) names.push_back(n.substr(0, n.size() - 5));
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::filesystem::path> write_artefact_seeds(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  for (const auto& name : schema_names()) {
    const h5::ArtefactSchema& schema = h5::artefact_schema(name);
    const auto path = dir / (name + ".h5");
    h5::Writer w(path, schema.artefact);
    for (const auto& ds : schema.datasets) {
      h5::Shape shape;
      for (const auto& d : ds.shape)
        shape.push_back(std::holds_alternative<std::uint64_t>(d) ? std::get<std::uint64_t>(d) : 2);
      std::uint64_t count = 1;
      for (auto d : shape) count *= d;
      if (ds.dtype == h5::DType::Float64)
        w.write(ds.path, std::vector<double>(count, 0.5), shape, "seed", ds.unit);
      else
        w.write(ds.path, std::vector<std::int64_t>(count, 1), shape, "seed", ds.unit);
    }
    for (const auto& a : schema.root_attributes) w.attribute("", a, std::string_view("seed"));
    w.commit({name, "inputs", "params", "key = 1\n", "build"});
    out.push_back(path);
  }
  return out;
}

}  // namespace isolayer::test
