// Running the project's programs as separate processes in tests.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace rt::test {

inline std::string binary(const std::string& relative) { return std::string(RT_BINARY_DIR) + "/" + relative; }
inline std::string source(const std::string& relative) { return std::string(RT_SOURCE_DIR) + "/" + relative; }

// RT_EMULATOR: the command that runs the build's programs when they are for
// another ISA than the host's (tools/arm64/run.sh: qemu-aarch64 -L SYSROOT),
// its words separated by spaces; unset or empty otherwise.
inline std::string emulator_command() {
  const char* e = std::getenv("RT_EMULATOR");
  return e != nullptr ? e : "";
}
inline std::vector<std::string> emulator() {
  std::vector<std::string> words;
  const std::string all = emulator_command();
  std::size_t i = 0;
  while (i < all.size()) {
    const std::size_t j = std::min(all.find(' ', i), all.size());
    if (j > i) words.push_back(all.substr(i, j - i));
    i = j + 1;
  }
  return words;
}

// A program of the build as a command for std::system: behind the emulator when there is one.
inline std::string program_command(const std::string& path) {
  const std::string e = emulator_command();
  return e.empty() ? path : e + " " + path;
}

// A child process with its stdout (or, with capture_stderr, its stderr; or
// both) on a pipe that read_line reads. A program of the build starts behind
// the emulator when there is one (scripts that start the build's programs
// themselves read RT_EMULATOR too: tools/scenegen.py).
class Child {
 public:
  Child(const std::vector<std::string>& argv_in, const std::map<std::string, std::string>& env = {}, bool capture_stdout = true,
        bool capture_stderr = false) {
    std::vector<std::string> argv = argv_in;
    const std::string build = std::string(RT_BINARY_DIR) + "/";
    if (!argv.empty() && argv[0].compare(0, build.size(), build) == 0) {
      const std::vector<std::string> emu = emulator();
      argv.insert(argv.begin(), emu.begin(), emu.end());
    }
    std::vector<std::string> envs;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string kv = *e;
      if (env.count(kv.substr(0, kv.find('='))) == 0) envs.push_back(kv);
    }
    for (const auto& [k, v] : env) envs.push_back(k + "=" + v);
    std::vector<char*> cargv, cenv;
    for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
    cargv.push_back(nullptr);
    for (const auto& e : envs) cenv.push_back(const_cast<char*>(e.c_str()));
    cenv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    int fds[2] = {-1, -1};
    const bool capture = capture_stdout || capture_stderr;
    if (capture) {
      if (pipe(fds) != 0) return;
      if (capture_stdout) posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
      if (capture_stderr) posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
      posix_spawn_file_actions_addclose(&fa, fds[0]);
      posix_spawn_file_actions_addclose(&fa, fds[1]);
    }
    if (posix_spawn(&pid_, cargv[0], &fa, nullptr, cargv.data(), cenv.data()) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    if (capture) {
      close(fds[1]);
      out_ = fds[0];
    }
  }
  ~Child() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int s) const { kill(pid_, s); }

  // Reads one line of stdout, waiting at most `timeout`. False on timeout/EOF.
  bool read_line(std::string& line, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto nl = buf_.find('\n');
      if (nl != std::string::npos) {
        line = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        return true;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char chunk[4096];
      const ssize_t n = read(out_, chunk, sizeof chunk);
      if (n <= 0) {
        usleep(10000);  // EOF: the child is gone
        return false;
      }
      buf_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  // Reads lines until one contains `text` (true), or `timeout` passes or the
  // output ends (false).
  bool wait_for_line(const std::string& text, std::chrono::milliseconds timeout, std::string* found = nullptr) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    std::string line;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0 || !read_line(line, left)) return false;
      if (line.find(text) != std::string::npos) {
        if (found != nullptr) *found = line;
        return true;
      }
    }
  }

  // Waits for the exit; returns the exit code, or -1 on timeout / a signal death.
  int wait_exit(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exited_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      usleep(10000);
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  bool exited_ = false;
  std::string buf_;
};

// A DDS domain id of its own for each test process, so parallel tests do not
// meet. Domains are split between the runners: tests 1-170,
// tools/accuracy.py 171-200, tools/soak.sh 201-230.
inline int unique_domain(int salt) { return 1 + static_cast<int>((getpid() * 7 + salt) % 170); }

// Polls f every 10 ms until it holds or `ms` have passed (measured on the
// clock, so a slow f does not stretch the deadline): a test waits for a
// state, never for a fixed time.
template <class F> bool eventually(F f, int ms = 10000) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  for (;;) {
    if (f()) return true;
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// Cyclone DDS on loopback only. Under the emulator without multicast: qemu-user
// does not emulate IP_MULTICAST_IF, and a participant that needs it is not created.
inline std::map<std::string, std::string> loopback_dds_env() {
  const char* file = emulator_command().empty() ? "tests/cyclonedds-loopback.xml" : "tests/cyclonedds-loopback-unicast.xml";
  return {{"CYCLONEDDS_URI", "file://" + source(file)}};
}

}  // namespace rt::test
