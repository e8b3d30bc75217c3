// Starts the project's programs as real child processes for the integration tests: every wait is bounded.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace rotor::testing {

struct Process {
  pid_t pid = -1;
  std::string stderr_path;
  int status = 0;
  bool finished = false;

  /// Waits at most `timeout`; kills the process group when it overruns (the test then fails on status).
  bool wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid, &status, WNOHANG) == pid) return finished = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return false;
  }
  int exit_code() const { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }
  bool crashed() const { return WIFSIGNALED(status); }
  std::string stderr_text() const {
    std::ifstream in(stderr_path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

inline std::string bin(const std::string& program) { return std::string(ROTOR_BIN_DIR) + "/" + program; }

/// Starts argv[0] with stdout and stderr to `stderr_path`.
inline Process start(const std::vector<std::string>& argv, const std::string& stderr_path) {
  Process p;
  p.stderr_path = stderr_path;
  p.pid = fork();
  if (p.pid == 0) {
    const int fd = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  return p;
}

/// The directories temp_dir() made: removed when the test program ends with every test passed, kept
/// for inspection when one failed (each suite run used to leave its run folders behind in /tmp).
class TempDirs {
 public:
  void add(std::filesystem::path d) {
    const std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(std::move(d));
  }
  ~TempDirs() {
    if (!::testing::UnitTest::GetInstance()->Passed()) return;
    std::error_code ec;  // best effort: a folder still in use stays
    for (const auto& d : dirs_) std::filesystem::remove_all(d, ec);
  }

 private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> dirs_;
};

/// A fresh temporary directory per test (see TempDirs).
inline std::filesystem::path temp_dir(const std::string& name) {
  static TempDirs made;
  auto d = std::filesystem::temp_directory_path() / ("rotor-test-" + name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  made.add(d);
  return d;
}

/// Numeric CSV (header skipped): rows of doubles.
inline std::vector<std::vector<double>> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(row);
  }
  return rows;
}

/// A PNG file (signature) of more than a kilobyte: a plot that was drawn, not an empty figure.
inline bool is_png(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return std::filesystem::exists(p) && std::filesystem::file_size(p) > 1000 &&
         std::string(sig + 1, 3) == "PNG";
}

}  // namespace rotor::testing
