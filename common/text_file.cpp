#include "text_file.h"

#include "error.h"

#include <fstream>
#include <sstream>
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

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace isolayer
