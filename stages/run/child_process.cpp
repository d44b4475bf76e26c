#include "child_process.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>

namespace isolayer::run {

std::filesystem::path executable_dir() { return std::filesystem::read_symlink("/proc/self/exe").parent_path(); }

ChildResult run_child(const std::filesystem::path& program, const std::vector<std::string>& args, bool capture) {
  int pipe_fd[2] = {-1, -1};
  if (capture && ::pipe(pipe_fd) != 0) throw std::runtime_error("pipe failed");
  std::vector<std::string> argv_store;
  argv_store.push_back(program.string());
  argv_store.insert(argv_store.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_store) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
    if (capture) {
      ::dup2(pipe_fd[1], STDOUT_FILENO);
      ::close(pipe_fd[0]);
      ::close(pipe_fd[1]);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ChildResult result;
  if (capture) {
    ::close(pipe_fd[1]);
    char buf[4096];
    ssize_t n;
    while ((n = ::read(pipe_fd[0], buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR))
      if (n > 0) result.out.append(buf, static_cast<std::size_t>(n));
    ::close(pipe_fd[0]);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("waitpid failed");
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

std::optional<std::string> run_isolated(const std::function<std::optional<std::string>()>& check) {
  int fd[2];
  if (::pipe(fd) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {  // the answer as one byte (0: none, 1: a text follows) and the text
    ::close(fd[0]);
    std::string answer = "0";
    try {
      if (const auto r = check()) answer = "1" + *r;
    } catch (const std::exception& e) {
      answer = std::string("1internal error: ") + e.what();
    }
    for (std::size_t at = 0; at < answer.size();) {
      const ssize_t n = ::write(fd[1], answer.data() + at, answer.size() - at);
      if (n <= 0) ::_exit(1);
      at += static_cast<std::size_t>(n);
    }
    ::_exit(0);
  }
  ::close(fd[1]);
  std::string answer;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fd[0], buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR))
    if (n > 0) answer.append(buf, static_cast<std::size_t>(n));
  ::close(fd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("waitpid failed");
  if (WIFSIGNALED(status)) return "crashed: signal " + std::to_string(WTERMSIG(status));
  if (answer.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return "crashed: no answer";
  if (answer[0] == '0') return std::nullopt;
  return answer.substr(1);
}

}  // namespace isolayer::run
