#pragma once
// Small artefacts that pass their schema, one per schema compiled into the binaries, for the
// artefact fuzzer's seeds and the corruption tests: every dataset the schema lists, of its
// dtype, with each symbolic dimension 2, and every root attribute.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace isolayer::test {

// The artefact names of the embedded schemas ("field", "layers", ...).
std::vector<std::string> schema_names();

// What to fill an artefact with: the size of each symbolic dimension of its schema ("vertices"),
// and each dataset's values (count of them, for its path).
struct ArtefactContent {
  std::function<std::uint64_t(const std::string& symbol)> dimension;
  std::function<std::vector<double>(const std::string& path, std::uint64_t count)> doubles;
  std::function<std::vector<std::int64_t>(const std::string& path, std::uint64_t count)> ints;
};

// Content drawn from a source of bytes (a fuzzer's input, a random generator): each symbolic
// dimension 0 to max_dimension - 1, numbers in [-4, 28), integers -2 to 13 (so that offsets
// and indices are now consistent, now not), or 0, 1, 2, ... for offsets when offsets_in_order.
ArtefactContent content_from_bytes(std::function<unsigned()> next, unsigned max_dimension, bool offsets_in_order);

// Writes an artefact of schema `name` at `path` with every dataset the schema lists, filled as
// `content` says, every root attribute "seed", and valid checksums: whatever it holds, it passes
// validation, so that a reader's own checks are what is tried.
void write_artefact(const std::filesystem::path& path, const std::string& name, const ArtefactContent& content);

// Writes DIR/<artefact>.h5 for each schema; returns the paths.
std::vector<std::filesystem::path> write_artefact_seeds(const std::filesystem::path& dir);

}  // namespace isolayer::test
