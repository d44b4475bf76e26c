#pragma once
// XDMF sidecars: a small XML file beside an artefact that tells ParaView (or VisIt) how to
// draw the HDF5 datasets in it, so the file opens as it is.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace isolayer::xdmf {

struct Attribute {
  std::string name;     // as ParaView shows it
  std::string dataset;  // path in the artefact
  bool per_cell = false;  // per element instead of per point
  int components = 1;     // 1 (scalar) or 3 (vector)
  std::uint64_t count = 0;
  bool integer = false;   // int64 data (flags, counts)
};

struct Grid {
  std::string name;
  std::string topology;  // "Triangle" or "Polyline"
  std::string connectivity;  // dataset of element vertex indices (global)
  std::uint64_t elements = 0;
  int nodes_per_element = 3;
  std::string geometry;  // dataset of point coordinates
  std::uint64_t points = 0;
  int dimensions = 3;    // 2 for planar points (XY)
  std::vector<Attribute> attributes;
};

// Writes <artefact without .h5>.xmf beside `artefact` (atomically). Datasets are referred
// to by the artefact's file name, so the pair can be moved together.
void write_sidecar(const std::filesystem::path& artefact, const std::vector<Grid>& grids);

// The sidecar path of an artefact.
std::filesystem::path sidecar_path(const std::filesystem::path& artefact);

// A sidecar checked against its artefact: every data item names a dataset of that file which
// exists with the dimensions the item states (what a reader such as ParaView needs).
struct SidecarCheck {
  std::size_t grids = 0;
  std::size_t items = 0;              // data items checked
  std::vector<std::string> problems;  // one line each; empty when the sidecar matches
};
// Throws InputError when the sidecar or the artefact cannot be read.
SidecarCheck check_sidecar(const std::filesystem::path& artefact);

}  // namespace isolayer::xdmf
