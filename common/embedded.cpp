#include "embedded.h"

#include <stdexcept>
#include <string>

namespace isolayer::embedded {

std::string_view text(std::string_view name) {
  for (const File& f : files())
    if (f.name == name) return f.text;
  throw std::out_of_range("no embedded file " + std::string(name));
}

}  // namespace isolayer::embedded
