#include "log.h"

#include <unistd.h>

#include <cstdio>

namespace isolayer {
namespace {
std::string g_prefix = "isolayer";
bool g_quiet = false;
}  // namespace

void set_log_prefix(std::string prefix) { g_prefix = std::move(prefix); }
void set_log_quiet(bool quiet) { g_quiet = quiet; }

void log_line(std::string_view message) {
  if (g_quiet) return;
  std::fprintf(stderr, "%s: %.*s\n", g_prefix.c_str(), static_cast<int>(message.size()), message.data());
}

Progress::Progress(std::string label, long total)
    : label_(std::move(label)),
      total_(total),
      draw_(!g_quiet && isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::step() {
  const long done = ++done_;
  if (draw_) update(done);
}

void Progress::update(long done) {
  if (!draw_) return;
  std::lock_guard lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  // Draw only once a step has run for a while, and then at most ten times a second.
  if (now - start_ < std::chrono::milliseconds(500) || now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const int percent = total_ > 0 ? static_cast<int>(100 * done / total_) : 0;
  std::fprintf(stderr, "\r%s: %s %3d%%", g_prefix.c_str(), label_.c_str(), percent);
  std::fflush(stderr);
}

Progress::~Progress() {
  if (draw_ && last_ != start_) std::fprintf(stderr, "\r%s: %s done\033[K\n", g_prefix.c_str(), label_.c_str());
}

}  // namespace isolayer
