#pragma once
// The [path] parameters: their keys, units, ranges and defaults (the one home of each
// default; PathOptions' in-class values are tested against them), and the options they make.
#include <vector>

#include "machine.h"
#include "params.h"
#include "path.h"

namespace isolayer::path {

std::vector<ParamSpec> param_specs();

// @param path    the resolved [path] section (path.head_clearance is read by the stage's main)
// @param process the resolved [process] section: s_d, τ_l, τ_u, the filament, the HT threshold
//                (the HT cone's half-angle acos(1 / HT), Eq. 1), and the "none" defaults
//                path.link_max_mm = 2 s_d, path.seam_shift_mm = s_d
// @param machine the machine: path.max_tilt_deg = "none" is the tilt its limits reach
// @throw InputError when process.tau_min_mm is not below process.tau_max_mm
PathOptions options_from(const Params& path, const Params& process, const machine::Machine& machine);

}  // namespace isolayer::path
