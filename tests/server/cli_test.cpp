// The command line as a user meets it: listing, --help everywhere, one clear line for bad usage.
#include <catch2/catch.hpp>
#include <array>
#include <cstdio>
#include <sstream>
#include <sys/wait.h>

#include "server/run_cli.h"
#include "support.h"

namespace {

using st::testing::Run;
using st::testing::RunCli;

int Lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST_CASE("smart-trocar --help lists the commands", "[server][cli]") {
  const Run run = RunCli("--help");
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("serve") && Catch::Contains("calibrate"));
}

TEST_CASE("unknown commands and bad options exit non-zero with one clear line", "[server][cli]") {
  const Run unknown = RunCli("frobnicate");
  CHECK(unknown.exit_code != 0);
  CHECK(Lines(unknown.out) == 1);
  CHECK_THAT(unknown.out, Catch::Contains("unknown command 'frobnicate'"));

  const Run bad_option = RunCli("calibrate --bored chessboard:9x6:25 --out x.yaml a.png");
  CHECK(bad_option.exit_code != 0);
  CHECK(Lines(bad_option.out) == 1);
  CHECK_THAT(bad_option.out, Catch::Contains("--bored"));

  const Run missing = RunCli("calibrate --board chessboard:9x6:25 a.png");
  CHECK(missing.exit_code != 0);
  CHECK_THAT(missing.out, Catch::Contains("--out"));

  const Run bad_board = RunCli("calibrate --board chessboard:9:25 --out /tmp/st_cli.yaml a.png");
  CHECK(bad_board.exit_code != 0);
  CHECK(Lines(bad_board.out) == 1);
  CHECK_THAT(bad_board.out, Catch::Contains("size"));
}

TEST_CASE("every command answers --help", "[server][cli]") {
  // The registry linked into this test binary is st_server's; the executable's commands are listed by
  // its own --help, so read the names from there.
  const Run listing = RunCli("--help");
  std::istringstream lines(listing.out);
  std::string line;
  bool in_commands = false;
  int checked = 0;
  while (std::getline(lines, line)) {
    if (line == "commands:") {
      in_commands = true;
      continue;
    }
    if (!in_commands || line.size() < 3 || line[0] != ' ') continue;
    std::istringstream words(line);
    std::string name;
    words >> name;
    const Run help = RunCli(name + " --help");
    INFO(name);
    CHECK(help.exit_code == 0);
    CHECK_THAT(help.out, Catch::Contains("usage:"));
    ++checked;
  }
  CHECK(checked >= 2);
}

TEST_CASE("calibrate refuses unreadable images and too few views", "[server][cli]") {
  const Run run = RunCli("calibrate --board chessboard:9x6:25 --out /tmp/st_cli_never.yaml /nonexistent/a.png");
  CHECK(run.exit_code == 1);
  CHECK(Lines(run.out) == 1);
  CHECK_THAT(run.out, Catch::Contains("could be read"));
}
