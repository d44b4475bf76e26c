#pragma once
// The steps of Section 2.3's decomposition that its two ways of making layers share: the
// surface and planar ones (decomposition.cpp) and the volume field's (decompose_volume.cpp).
// Internal to the slice stage.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "clip_to_solid.h"
#include "decomposition.h"
#include "decomposition_result.h"
#include "field.h"
#include "printed_part.h"

namespace isolayer::slice::detail {

// Per vertex the signed distance to what is printed (parallel over vertices).
void measure(std::vector<LayerPatch>& patches, const part::PrintedPart& printed);

double min_thickness(const std::vector<LayerPatch>& patches);

// Vertices thicker than τ_u whose sub-layer pass points (Fig. 18: q' + (k/n)(q - q'),
// k = 1 .. n-1) leave the part: their supporting point is across free space (another leg).
std::size_t passes_outside(const std::vector<LayerPatch>& patches, const harmonic::SolidClipper& solid, double tau_max,
                           double tolerance);

// Where the decomposition ends: every vertex of the part above the last level (its field
// value `level(v)` > δ) must lie within `tolerance` of what is printed, else part of the part
// would be left out.
// `hint`, where given, says why of the farthest vertex (appended to the message).
// @throw InputError naming the level, the farthest such vertex and its distance.
// `too_thin` (volume layers): which vertices lie in a feature no bead can lay; those far from
// everything printed are counted in `thin` instead of stopping the decomposition.
void check_nothing_left(const field::FieldResult& field, const Eigen::VectorXd& level, const part::PrintedPart& printed,
                        double delta, double tolerance, const std::string& why,
                        const std::function<std::string(Eigen::Index)>& hint = {},
                        const std::function<bool(Eigen::Index)>& too_thin = {}, Decomposition::TooThin* thin = nullptr);

// The printed part at the start: S0, the base faces, growing upwards.
void add_base(part::PrintedPart& printed, const field::FieldResult& field);

// Faces under printed material (Fig. 11) are cut away. Deeper than τ_u (a layer's largest
// thickness), that is a layer dipping into the part printed already, its shape wrong, and at
// most max_trimmed_share of a patch's area may go (shallower dips are overlaps of less than a
// layer, which cutting mends: the ring's top levels dip 0.38 mm over 44 % of a patch); within
// τ_l the layer coincides with printed material to printing accuracy (a
// flat top's layers lying on the top face), as does a patch thinner than τ_l everywhere,
// which prints nothing of its own. Where Eq. 11 gave up (`gave_up`: the thin side of the
// bracket is kept), faces thinner than τ_l are cut away too. What is cut away thin is left to
// the next level, measured against what is printed without it. Empty patches are dropped.
// @throw InputError naming the level and patch where more than max_trimmed_share would go
void cut_away(std::vector<LayerPatch>& patches, LevelRecord& record, double level_delta, bool gave_up, Decomposition& d,
              const DecompositionOptions& o);

// Appends a final level: sub-layer passes and HT, the layers join the printed part.
void accept(Decomposition& d, part::PrintedPart& printed, LevelRecord record, std::vector<LayerPatch>& patches,
            double layer_thickness, double tau_max, const std::vector<Eigen::VectorXd>* per_unit = nullptr);

// Section 2.3's decomposition on the volume field's levels (decompose_volume.cpp).
Decomposition decompose_volume(const field::FieldResult& field, const harmonic::SolidClipper& solid,
                               const DecompositionOptions& o);

}  // namespace isolayer::slice::detail
