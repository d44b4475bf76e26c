#pragma once
// Content hashes for provenance and dataset checksums (xxHash XXH3, 64 bit).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace isolayer {

std::uint64_t hash_bytes(const void* data, std::size_t size, std::uint64_t seed = 0);
inline std::uint64_t hash_text(std::string_view s) { return hash_bytes(s.data(), s.size()); }

// Hash of a whole file's bytes; throws InputError naming the file when it cannot be read.
std::uint64_t hash_file(const std::filesystem::path& path);

// Sixteen lower-case hex digits.
std::string hex64(std::uint64_t h);

}  // namespace isolayer
