#pragma once
// Text files: a whole file read at once, and text outputs (sidecars, the viewer page) written atomically like the artefacts: to a
// temporary name, then renamed, so a killed run never leaves a file that looks complete.
#include <filesystem>
#include <string>
#include <string_view>

namespace isolayer {

// @throw IoError naming the file and the system's reason (No space left on device) when it
//        cannot be written; nothing is left at `path` then, nor at the temporary name.
void write_text_atomically(const std::filesystem::path& path, std::string_view text);

// The whole file as bytes. @throw InputError naming the file when it cannot be opened.
std::string read_text_file(const std::filesystem::path& path);

}  // namespace isolayer
