#pragma once
/// Runs the primgrasp program as a child process and captures what it prints.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace primgrasp::testing {

struct CliRun {
  int status = -1;  ///< exit status
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// `args` is appended to the program path as shell words (quote them yourself).
inline CliRun run_cli(const std::string& args) {
  static int counter = 0;
  const std::string base = ::testing::TempDir() + "primgrasp_cli_" + std::to_string(getpid()) +
                           "_" + std::to_string(counter++);
  const std::string command = std::string("'") + PRIMGRASP_CLI + "' " + args + " >'" + base +
                              ".out' 2>'" + base + ".err' </dev/null";
  const int raw = std::system(command.c_str());
  CliRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  auto slurp = [](const std::string& file) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    std::remove(file.c_str());
    return s.str();
  };
  run.out = slurp(base + ".out");
  run.err = slurp(base + ".err");
  return run;
}

}  // namespace primgrasp::testing
