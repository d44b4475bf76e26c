#pragma once
// The [harmonic] parameters, shared by the harmonic stage and the slice stage.
#include <vector>

#include "params.h"

namespace isolayer::harmonic {

std::vector<ParamSpec> param_specs();

}  // namespace isolayer::harmonic
