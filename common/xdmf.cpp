#include "xdmf.h"

#include <fstream>
#include <regex>
#include <sstream>

#include "error.h"
#include "h5file.h"
#include "text_file.h"

namespace isolayer::xdmf {
namespace {

std::string item(const std::string& file, const std::string& dataset, const std::string& dims, const char* type) {
  std::ostringstream s;
  s << "        <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\"8\" Format=\"HDF\">"
    << file << ":/" << dataset << "</DataItem>\n";
  return s.str();
}

}  // namespace

std::filesystem::path sidecar_path(const std::filesystem::path& artefact) {
  auto p = artefact;
  p.replace_extension(".xmf");
  return p;
}

void write_sidecar(const std::filesystem::path& artefact, const std::vector<Grid>& grids) {
  const std::string file = artefact.filename().string();
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  for (const Grid& g : grids) {
    x << "    <Grid Name=\"" << g.name << "\" GridType=\"Uniform\">\n";
    x << "      <Topology TopologyType=\"" << g.topology << "\" NumberOfElements=\"" << g.elements << "\"";
    if (g.topology == "Polyline") x << " NodesPerElement=\"" << g.nodes_per_element << "\"";
    x << ">\n" << item(file, g.connectivity, std::to_string(g.elements) + " " + std::to_string(g.nodes_per_element), "Int");
    x << "      </Topology>\n      <Geometry GeometryType=\"" << (g.dimensions == 2 ? "XY" : "XYZ") << "\">\n"
      << item(file, g.geometry, std::to_string(g.points) + " " + std::to_string(g.dimensions), "Float")
      << "      </Geometry>\n";
    for (const Attribute& a : g.attributes) {
      x << "      <Attribute Name=\"" << a.name << "\" AttributeType=\"" << (a.components == 3 ? "Vector" : "Scalar")
        << "\" Center=\"" << (a.per_cell ? "Cell" : "Node") << "\">\n";
      const std::string dims = a.components == 1 ? std::to_string(a.count) : std::to_string(a.count) + " 3";
      x << item(file, a.dataset, dims, a.integer ? "Int" : "Float") << "      </Attribute>\n";
    }
    x << "    </Grid>\n";
  }
  x << "  </Domain>\n</Xdmf>\n";
  write_text_atomically(sidecar_path(artefact), x.str());
}

namespace {


std::string shape_text(const h5::Shape& shape) {
  std::string t;
  for (auto d : shape) {
    if (!t.empty()) t += ' ';
    t += std::to_string(d);
  }
  return t;
}

}  // namespace

SidecarCheck check_sidecar(const std::filesystem::path& artefact) {
  const auto path = sidecar_path(artefact);
  const std::string xml = read_text_file(path);
  const h5::Reader r(artefact);
  SidecarCheck c;
  static const std::regex grid(R"re(<Grid\b)re");
  c.grids = static_cast<std::size_t>(std::distance(std::sregex_iterator(xml.begin(), xml.end(), grid), std::sregex_iterator()));
  // The items write_sidecar writes: <DataItem Dimensions="n m" ... Format="HDF">file:/dataset</DataItem>
  static const std::regex item(R"re(<DataItem\s+Dimensions="([^"]*)"[^>]*Format="HDF"[^>]*>([^<:]*):/?([^<]*)</DataItem>)re");
  const std::string file = artefact.filename().string();
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator(); ++it) {
    ++c.items;
    const std::string dims = (*it)[1], named = (*it)[2], dataset = (*it)[3];
    if (named != file) {
      c.problems.push_back(path.filename().string() + ": refers to " + named + ", not " + file);
    } else if (!r.has(dataset)) {
      c.problems.push_back(path.filename().string() + ": dataset " + dataset + " is not in " + file);
    } else if (const std::string actual = shape_text(r.info(dataset).shape); actual != dims) {
      c.problems.push_back(path.filename().string() + ": " + dataset + " is stated " + dims + " but is " + actual);
    }
  }
  if (c.grids == 0 || c.items == 0) c.problems.push_back(path.filename().string() + ": holds no grid or no data item");
  return c;
}

}  // namespace isolayer::xdmf
