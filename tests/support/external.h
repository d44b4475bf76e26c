#pragma once
// What the inspection tests need beyond the project's own programs: running Debian tools
// (headless Chromium, ParaView's pvbatch, /usr/bin/python3) and reading the PNG files they
// and the plots write.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.h"

namespace isolayer::test {

// Runs argv[0] (an absolute path) with the rest as arguments, capturing stdout and stderr.
// Fails the test (not skips it) when the program is not installed.
Run run_external(const std::vector<std::string>& argv);

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes a pixel, row by row
};
// Throws std::runtime_error naming the file when it is not a readable PNG.
Image read_png(const std::filesystem::path& path);

struct PixelStats {
  double variance = 0;          // of grey values 0..255 over the region
  double non_white = 0;         // fraction of pixels not (near) white
  std::size_t distinct_colours = 0;
};
// Over the rectangle [x0, x1) x [y0, y1) (clamped to the image).
PixelStats pixel_stats(const Image& image, int x0 = 0, int y0 = 0, int x1 = 1 << 30, int y1 = 1 << 30);

}  // namespace isolayer::test
