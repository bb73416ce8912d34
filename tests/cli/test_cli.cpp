// End-to-end checks of the tagalong executable's conventions: --help on every
// command, exit code 2 for bad usage, 0 for success.
#include <fstream>
#include <sstream>

#include <doctest/doctest.h>

#include "test_support.hpp"

using namespace tagalong;

using test::read_text;

TEST_CASE("tagalong --help lists commands and every command has --help") {
  test::TempDir tmp("cli");
  REQUIRE(test::run_tagalong("--help", tmp.file("help.txt")) == 0);
  const std::string help = read_text(tmp.file("help.txt"));
  CHECK(help.find("demo") != std::string::npos);
  // Every subcommand named in the help answers --help with exit 0.
  std::istringstream lines(help);
  std::string line;
  bool in_sub = false;
  int checked = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("Subcommands:", 0) == 0) { in_sub = true; continue; }
    if (!in_sub || line.size() < 3 || line[0] != ' ') continue;
    std::istringstream w(line);
    std::string name;
    w >> name;
    CAPTURE(name);
    CHECK(test::run_tagalong(name + " --help") == 0);
    ++checked;
  }
  CHECK(checked >= 1);
}

TEST_CASE("tagalong exits 2 on bad usage") {
  CHECK(test::run_tagalong("") == 2);
  CHECK(test::run_tagalong("no-such-command") == 2);
  CHECK(test::run_tagalong("demo --no-such-flag") == 2);
}
