#pragma once
// Runs the real `beckon` binary (BECKON_CLI) with arguments (its exit status, stdout and
// stderr), or a bash script of several commands; reads what they wrote to a file.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "temp_dir.h"

namespace beckon::test {

struct CliResult {
  int status = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

/// `beckon ARGS` through the shell (stderr goes to a file in `dir`).
inline CliResult RunCli(const std::string& args, const TempDir& dir) {
  const std::string err_path = dir.Path("stderr.txt");
  const std::string command = std::string(BECKON_CLI) + " " + args + " 2>" + err_path;
  FILE* pipe = ::popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  CliResult r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) r.out += buf;
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_path);
  r.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return r;
}

/// A bash script (written to a file in `dir`: no quoting games) run with pipefail: its stdout,
/// and its exit status in *status; stderr goes where the script sends it.
inline std::string RunBash(const TempDir& dir, const std::string& script, int* status) {
  const std::string path = dir.Path("script.sh");
  std::ofstream(path) << "set -o pipefail\n" << script << "\n";
  FILE* pipe = ::popen(("bash " + path).c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  const int s = ::pclose(pipe);
  *status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return out;
}

/// The whole file ("" if it cannot be read).
inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace beckon::test
