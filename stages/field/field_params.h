#pragma once
// The [field] parameters: their keys, units, ranges and defaults (the one home of each
// default; FieldOptions' in-class values are tested against them), and the options they make.
#include <vector>

#include "field.h"
#include "params.h"

namespace isolayer::field {

std::vector<ParamSpec> param_specs();

// @param field   the resolved [field] section
// @param process the resolved [process] section: τ_l and s_d set the size check's smallest part
//                and the remesh edge where field.remesh_edge_mm is "none"
// @throw InputError for values the ranges alone cannot rule out (a build volume size not
//        positive, a remesh edge or tolerance not positive)
FieldOptions options_from(const Params& field, const Params& process);

}  // namespace isolayer::field
