#include "stage_readers.h"

#include "contours_io.h"
#include "field/field_io.h"
#include "fill_io.h"
#include "harmonic/harmonic_io.h"
#include "path/path_io.h"
#include "slice/slice_io.h"

namespace isolayer::test {

const std::vector<StageReader>& stage_readers() {
  static const std::vector<StageReader> readers = {
      {"field", [](const std::filesystem::path& p) { (void)field::read_field(p); }},
      {"contours", [](const std::filesystem::path& p) { (void)contours::read_contours(p); }},
      {"fill", [](const std::filesystem::path& p) { (void)fill::read_fill(p); }},
      {"layers", [](const std::filesystem::path& p) { (void)harmonic::read_layers(p); }},
      {"slice", [](const std::filesystem::path& p) { (void)slice::read_slice_layers(p); }},
      {"path", [](const std::filesystem::path& p) { (void)path::read_toolpath(p); }},
  };
  return readers;
}

}  // namespace isolayer::test
