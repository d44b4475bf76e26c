#include "artefact_seeds.h"

#include <algorithm>
#include <map>
#include <memory>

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

ArtefactContent content_from_bytes(std::function<unsigned()> next, unsigned max_dimension, bool offsets_in_order) {
  auto dims = std::make_shared<std::map<std::string, std::uint64_t>>();
  return {[=](const std::string& symbol) {
            if (!dims->count(symbol)) (*dims)[symbol] = next() % max_dimension;
            return (*dims)[symbol];
          },
          [=](const std::string&, std::uint64_t n) {
            std::vector<double> v(n);
            for (auto& x : v) x = next() / 8.0 - 4.0;
            return v;
          },
          [=](const std::string& path, std::uint64_t n) {
            std::vector<std::int64_t> v(n);
            for (std::size_t k = 0; k < v.size(); ++k)
              v[k] = offsets_in_order && path.ends_with("offsets") ? static_cast<std::int64_t>(k)
                                                                   : static_cast<std::int64_t>(next() % 16) - 2;
            return v;
          }};
}

void write_artefact(const std::filesystem::path& path, const std::string& name, const ArtefactContent& content) {
  const h5::ArtefactSchema& schema = h5::artefact_schema(name);
  h5::Writer w(path, schema.artefact);
  for (const auto& ds : schema.datasets) {
    h5::Shape shape;
    for (const auto& d : ds.shape)
      shape.push_back(std::holds_alternative<std::uint64_t>(d) ? std::get<std::uint64_t>(d)
                                                               : content.dimension(std::get<std::string>(d)));
    std::uint64_t count = 1;
    for (auto d : shape) count *= d;
    if (ds.dtype == h5::DType::Float64)
      w.write(ds.path, content.doubles(ds.path, count), shape, "seed", ds.unit);
    else
      w.write(ds.path, content.ints(ds.path, count), shape, "seed", ds.unit);
  }
  for (const auto& a : schema.root_attributes) w.attribute("", a, std::string_view("seed"));
  w.commit({name, "inputs", "params", "key = 1\n", "build"});
}

std::vector<std::filesystem::path> write_artefact_seeds(const std::filesystem::path& dir) {
  const ArtefactContent seed{[](const std::string&) { return std::uint64_t{2}; },
                             [](const std::string&, std::uint64_t n) { return std::vector<double>(n, 0.5); },
                             [](const std::string&, std::uint64_t n) { return std::vector<std::int64_t>(n, 1); }};
  std::vector<std::filesystem::path> out;
  for (const auto& name : schema_names()) {
    out.push_back(dir / (name + ".h5"));
    write_artefact(out.back(), name, seed);
  }
  return out;
}

}  // namespace isolayer::test
