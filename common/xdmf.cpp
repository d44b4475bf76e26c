#include "xdmf.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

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
  const auto path = sidecar_path(artefact);
  auto temp = path;
  temp += ".tmp";
  {
    std::ofstream out(temp);
    out << x.str();
    if (!out) throw std::runtime_error(temp.string() + ": cannot be written");
  }
  std::filesystem::rename(temp, path);
}

}  // namespace isolayer::xdmf
