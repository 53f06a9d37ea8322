// Runs the built smart-trocar executable as a user would and captures what it prints.
#pragma once
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

#include "support.h"

namespace st::testing {

struct Run {
  int exit_code = -1;
  std::string out;  // stdout and stderr together
};

inline Run RunCli(const std::string& args) {
  const std::string command = (binary_dir() / "smart-trocar").string() + " " + args + " 2>&1";
  Run run;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe)) run.out += buffer.data();
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

}  // namespace st::testing
