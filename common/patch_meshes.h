#pragma once
// Layer patches' meshes gathered for an artefact: CSR by patch (vertices, faces with indices
// local to their patch) plus the same faces with global indices for viewers (XDMF).
#include <cstdint>
#include <string>
#include <vector>

#include "h5file.h"
#include "mesh.h"

namespace isolayer {

struct PatchMeshes {
  std::vector<double> vertices;
  std::vector<std::int64_t> faces, global_faces, vertex_offsets{0}, face_offsets{0};

  void append(const TriangleMesh& m) {
    const std::int64_t base = vertex_offsets.back();
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) vertices.insert(vertices.end(), {m.V(v, 0), m.V(v, 1), m.V(v, 2)});
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
      faces.insert(faces.end(), {m.F(f, 0), m.F(f, 1), m.F(f, 2)});
      global_faces.insert(global_faces.end(), {base + m.F(f, 0), base + m.F(f, 1), base + m.F(f, 2)});
    }
    vertex_offsets.push_back(static_cast<std::int64_t>(vertices.size() / 3));
    face_offsets.push_back(static_cast<std::int64_t>(faces.size() / 3));
  }
  std::uint64_t vertex_count() const { return vertices.size() / 3; }
  std::uint64_t face_count() const { return faces.size() / 3; }

  // <group>/vertices and <group>/faces (CSR) and view/faces.
  void write(h5::Writer& w, const std::string& group, const std::string& what) const {
    w.write_csr(group + "/vertices", vertices, 3, vertex_offsets, what + " vertices, patch by patch", "mm");
    w.write_csr(group + "/faces", faces, 3, face_offsets, what + " triangles, vertex indices local to the patch");
    w.write("view/faces", std::span<const std::int64_t>(global_faces), {face_count(), 3},
            what + " triangles with global vertex indices (for viewers)");
  }
};

// The patch meshes written by PatchMeshes::write, read back with every offset and face index
// checked (h5::Reader::read_csr): `patches` meshes, and the vertices' offsets for datasets
// that hold a value per vertex.
struct ReadPatchMeshes {
  std::vector<TriangleMesh> meshes;
  std::vector<std::int64_t> vertex_offsets;
};
inline ReadPatchMeshes read_patch_meshes(const h5::Reader& r, const std::string& group, std::size_t patches) {
  const auto V = r.read_csr<double>(group + "/vertices", patches);
  const auto F = r.read_csr<int>(group + "/faces", patches);
  r.check_local_indices(group + "/faces/data", F, V.offsets);
  ReadPatchMeshes out;
  out.meshes.resize(patches);
  for (std::size_t i = 0; i < patches; ++i) {
    out.meshes[i].V = V.item(i);
    out.meshes[i].F = F.item(i);
  }
  out.vertex_offsets = V.offsets;
  return out;
}

}  // namespace isolayer
