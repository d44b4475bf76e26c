#include "external.h"

#include <gtest/gtest.h>
#include <png.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <set>
#include <stdexcept>

namespace isolayer::test {

Run run_external(const std::vector<std::string>& argv) {
  Run r;
  if (argv.empty() || !std::filesystem::exists(argv[0])) {
    ADD_FAILURE() << (argv.empty() ? std::string("no program") : argv[0]) << " is not installed (tools/setup installs it)";
    return r;
  }
  const auto dir = temp_dir("external");
  const auto out = dir / "stdout", err = dir / "stderr";
  std::string cmd;
  for (const auto& a : argv) cmd += "'" + a + "' ";
  cmd += ">'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int raw = std::system(cmd.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

Image read_png(const std::filesystem::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw std::runtime_error(path.string() + ": not a readable PNG (" + png.message + ")");
  png.format = PNG_FORMAT_RGB;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  png_color white{255, 255, 255};  // transparent pixels composed onto white
  if (!png_image_finish_read(&png, &white, image.rgb.data(), 0, nullptr))
    throw std::runtime_error(path.string() + ": PNG cannot be decoded (" + png.message + ")");
  return image;
}

PixelStats pixel_stats(const Image& im, int x0, int y0, int x1, int y1) {
  x0 = std::clamp(x0, 0, im.width), x1 = std::clamp(x1, 0, im.width);
  y0 = std::clamp(y0, 0, im.height), y1 = std::clamp(y1, 0, im.height);
  double sum = 0, sum2 = 0, n = 0, non_white = 0;
  std::set<std::uint32_t> colours;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = &im.rgb[3 * (static_cast<std::size_t>(y) * im.width + x)];
      const double grey = (p[0] + p[1] + p[2]) / 3.0;
      sum += grey, sum2 += grey * grey, n += 1;
      if (std::min({p[0], p[1], p[2]}) < 240) non_white += 1;
      colours.insert((std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2]);
    }
  PixelStats s;
  if (n == 0) return s;
  s.variance = sum2 / n - (sum / n) * (sum / n);
  s.non_white = non_white / n;
  s.distinct_colours = colours.size();
  return s;
}

}  // namespace isolayer::test
