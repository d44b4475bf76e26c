#pragma once
// What decides whether an artefact is up to date: the hash of its inputs and of its
// parameters. Stages write these into their outputs; the runner recomputes and compares.
#include <filesystem>
#include <string>
#include <vector>

#include "params.h"

namespace isolayer {

// An isolayer artefact contributes its content hash (so re-running an upstream stage to
// the same result does not make downstream stale); any other file its bytes' hash.
std::string input_identity(const std::filesystem::path& input);
std::string inputs_hash(const std::vector<std::filesystem::path>& inputs);

// The hash of the parameters in force for a stage: the shared [process] section, its own,
// and any other stage's section it reads too (the slice stage rebuilds layers with the
// fill stage's parameters).
std::string params_hash(const Params& process, const Params& stage, const std::vector<Params>& also = {});
std::string params_text(const Params& process, const Params& stage, const std::vector<Params>& also = {});

}  // namespace isolayer
