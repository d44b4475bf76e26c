#pragma once
// A part's volume layers for the tests: its field (not remeshed), and slice's decomposition
// with slice.layers = "volume" at a 0.3 mm voxel, τ_l = 0.3 mm and τ_u = 1 mm.
#include "clip_to_solid.h"
#include "decomposition.h"
#include "field.h"

namespace isolayer::test {

struct VolumeLayers {
  slice::DecompositionOptions options;
  slice::Decomposition layers;
};

inline VolumeLayers volume_layers(const TriangleMesh& part) {
  field::FieldOptions fo;
  fo.remesh = field::RemeshMode::Never;
  const auto f = field::compute_field(part, fo, "test");
  const harmonic::SolidClipper solid(f.mesh);
  VolumeLayers v;
  v.options.method = slice::LayerMethod::Volume;
  v.options.volume.voxel = 0.3;
  v.options.tau_min = 0.3;
  v.options.tau_max = 1.0;
  v.layers = slice::decompose(f, solid, v.options);
  return v;
}

}  // namespace isolayer::test
