#include "cli.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace isolayer::test {

Run run_program(const std::string& program, const std::vector<std::string>& args, const std::vector<std::string>& env,
                const std::vector<std::string>& wrapper) {
  const auto dir = temp_dir("run");
  const auto out = dir / "stdout", err = dir / "stderr";
  std::string cmd;
  for (const auto& e : env) cmd += e + " ";
  for (const auto& w : wrapper) cmd += "'" + w + "' ";
  cmd += "'" + std::string(ISOLAYER_BIN_DIR) + "/" + program + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int raw = std::system(cmd.c_str());
  Run r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

std::filesystem::path temp_dir(const std::string& name) {
  static const auto root = [] {
    auto p = std::filesystem::temp_directory_path() / ("isolayer-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::temp_directory_path() / ("isolayer-test-" + std::to_string(::getpid())), ec);
    });
    return p;
  }();
  static int counter = 0;
  auto p = root / (name + "-" + std::to_string(counter++));
  std::filesystem::create_directories(p);
  return p;
}

std::filesystem::path model(const std::string& file) {
  const auto p = std::filesystem::path(ISOLAYER_TEST_PARTS_DIR) / file;
  if (!std::filesystem::exists(p)) ADD_FAILURE() << "test model missing: " << p;
  return p;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::vector<std::string> files_in(const std::filesystem::path& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) return files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(std::filesystem::relative(e.path(), dir).string());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace isolayer::test
