#include "text_file.h"

#include <fstream>
#include <stdexcept>

namespace isolayer {

void write_text_atomically(const std::filesystem::path& path, std::string_view text) {
  auto temp = path;
  temp += ".tmp";
  {
    std::ofstream out(temp, std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) throw std::runtime_error(temp.string() + ": cannot be written");
  }
  std::filesystem::rename(temp, path);
}

}  // namespace isolayer
