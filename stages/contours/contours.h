#pragma once
// The contours stage's algorithm: the sequence of iso-levels δ_k chosen by Eq. 10 from the
// base upwards, each level's loops (Eq. 3-5) and their grouping into layer patches.
#include <vector>

#include "level_choice.h"

namespace isolayer::contours {

struct Level {
  double delta = 0;
  double interval = 0;
  double mean_thickness = 0;  // Eq. 10 at the chosen interval
  int iterations = 0;
  IsoContour contour;
  std::vector<LayerPatch> patches;
};

struct ContoursOptions {
  LevelChoiceOptions choice;
  std::vector<double> levels;  // explicit levels instead of Eq. 10 (increasing, inside (0, δ_max))
};

// The base S0 as the first "layer below": its boundary l0 and d_p = +Z.
LayerBelow base_layer(const TriangleMesh& mesh, const std::vector<std::int64_t>& l0_vertices);

// One level: its contour and patches, given the interval that led to it.
Level make_level(const FieldSurface& surface, IsoContour contour, double interval, const LayerBelow& below);

// All levels from the base to δ_max.
std::vector<Level> compute_levels(const FieldSurface& surface, const LayerBelow& base, const ContoursOptions& options);

}  // namespace isolayer::contours
