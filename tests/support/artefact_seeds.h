#pragma once
// Small artefacts that pass their schema, one per schema compiled into the binaries, for the
// artefact fuzzer's seeds and the corruption tests: every dataset the schema lists, of its
// dtype, with each symbolic dimension 2, and every root attribute.
#include <filesystem>
#include <string>
#include <vector>

namespace isolayer::test {

// The artefact names of the embedded schemas ("field", "layers", ...).
std::vector<std::string> schema_names();

// Writes DIR/<artefact>.h5 for each schema; returns the paths.
std::vector<std::filesystem::path> write_artefact_seeds(const std::filesystem::path& dir);

}  // namespace isolayer::test
