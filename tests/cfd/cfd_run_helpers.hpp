// Helpers of the `aerobif cfd` tests that start the binary (AEROBIF_CFD_BINARY) as a child, signal
// it and look at its run directory: a tiny coarse slab case (seconds), a private temporary
// directory per test case, and the child's stderr searched anywhere (Open MPI may print first).
#pragma once

#include <doctest/doctest.h>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <fcntl.h>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace cfd_run {
namespace fs = std::filesystem;

/// The tiny quasi-2D case of test_cmd_cfd.cpp (coarse slab); the solver table is appended.
inline std::string tiny_case(const std::string& solver_keys) {
  return R"(
[cfd.mesh]
section = "naca0012"
points_around = 64
o_grid_cells = 8
first_height = 8e-3
growth = 1.4
far_field_radius = 10
[cfd.flow]
mach = 0.8
alpha_deg = 1.25
[cfd.solver]
)" + solver_keys;
}

/// A fresh directory of its own for one test case (ctest runs test cases side by side).
inline fs::path fresh_dir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / fmt::format("aerobif-test-{}-{}", tag, ::getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline fs::path write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

inline std::string read_text(const fs::path& p) {
  std::stringstream ss;
  ss << std::ifstream(p).rdbuf();
  return ss.str();
}

/// A child `aerobif cfd ARGS... --quiet`, stdout and stderr into files, with extra environment.
struct Child {
  pid_t pid = -1;
  fs::path out, err;
  int status = 0;
  bool done = false;

  Child(const std::vector<std::string>& args, const fs::path& log_dir, const std::vector<std::string>& env = {}) {
    out = log_dir / "stdout.txt";
    err = log_dir / "stderr.txt";
    std::vector<std::string> words{AEROBIF_CFD_BINARY, "cfd"};
    words.insert(words.end(), args.begin(), args.end());
    words.push_back("--quiet");
    std::vector<char*> argv;
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    std::vector<std::string> envs = env;
    for (char** e = environ; *e; ++e) {
      const std::string s = *e;
      bool overridden = false;
      for (const auto& mine : env) overridden |= s.substr(0, s.find('=')) == mine.substr(0, mine.find('='));
      if (!overridden) envs.push_back(s);
    }
    std::vector<char*> envp;
    for (auto& e : envs) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    REQUIRE(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp.data()) == 0);
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Child() {
    if (!done) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
    }
  }
  /// Polls `ready` every 20 ms for up to `seconds`; false if the child ended first or time ran out.
  bool wait_for(const std::function<bool()>& ready, double seconds = 120) {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds) {
      if (ready()) return true;
      if (!done && ::waitpid(pid, &status, WNOHANG) == pid) done = true;
      if (done) return ready();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  /// Waits for the end (SIGKILL after `seconds`); the exit code, or 128 + signal.
  int finish(double seconds = 120) {
    wait_for([] { return false; }, seconds);
    if (!done) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      done = true;
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string stderr_text() const { return read_text(err); }
};

/// Runs to the end; exit code and stderr.
struct Result {
  int code;
  std::string err;
};
inline Result run(const std::vector<std::string>& args, const fs::path& log_dir, const std::vector<std::string>& env = {}) {
  Child c(args, log_dir, env);
  const int code = c.finish(300);
  return {code, c.stderr_text()};
}

/// Data rows of DIR/history.csv (the header not counted).
inline int history_rows(const fs::path& file) {
  std::ifstream in(file);
  int n = -1;
  for (std::string line; std::getline(in, line);) ++n;
  return std::max(n, 0);
}

inline nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(std::ifstream(p)); }

}  // namespace cfd_run
