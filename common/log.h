#pragma once
// Messages and progress on stderr. Progress is drawn only when stderr is a terminal, so logs
// and CI output stay quiet and deterministic.
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <string_view>

namespace isolayer {

// One line on stderr, prefixed by the program name ("isolayer-field: ...").
void log_line(std::string_view message);
void set_log_prefix(std::string prefix);
// Silences log_line (for tests and --quiet).
void set_log_quiet(bool quiet);

// A progress indication for a step that may take more than a second:
//   Progress p("heat solve", n); ... p.update(i); ... (done on destruction)
// step() counts one more item done; both may be called from parallel workers.
class Progress {
 public:
  Progress(std::string label, long total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void update(long done);
  void step();

 private:
  std::string label_;
  long total_;
  bool draw_;
  std::atomic<long> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace isolayer
