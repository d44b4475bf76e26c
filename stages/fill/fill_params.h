#pragma once
// The [fill] parameters, shared by the fill stage and the slice stage (which rebuilds layers).
#include <vector>

#include "fill.h"
#include "params.h"

namespace isolayer::fill {

std::vector<ParamSpec> param_specs();
// Throws InputError for values that the ranges alone cannot rule out.
FillOptions options_from(const Params& fill, const Params& process);

}  // namespace isolayer::fill
