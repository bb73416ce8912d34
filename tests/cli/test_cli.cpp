// End-to-end checks of the tagalong executable's conventions: --help on every
// command, exit code 2 for bad usage, 0 for success.
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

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

TEST_CASE("counts and thread numbers out of range are bad usage (exit 2, the option named), not a crash or a run") {
  // Each failed differently before: --count -1 threw "cannot create std::vector
  // larger than max_size()" (exit 1), bench-tracker --logs 0 ran its ablation
  // on no logs and failed (exit 1), --scans 0 and --threads -2 ran (exit 0).
  test::TempDir tmp("cli_ranges");
  const std::string suite = std::string(TAGALONG_SOURCE_DIR) + "/configs/scenarios/suite.yaml";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"simulate --suite " + suite + " --count -1 --out " + tmp.file("s"), "--count"},
      {"simulate --suite " + suite + " --count 0 --out " + tmp.file("s"), "--count"},
      {"simulate --suite " + suite + " --count 1 --threads -1 --out " + tmp.file("s"), "--threads"},
      {"bench-tracker --logs 0", "--logs"},
      {"bench-tracker --scans 0", "--scans"},
      {"bench-tracker --frames -3", "--frames"},
      {"train --daimler " + tmp.file("none") + " --threads -2 --out " + tmp.file("m.h5"), "--threads"},
      {"eval --model " + tmp.file("m.h5") + " --threads -2", "--threads"},
      {"ablate --logs " + tmp.path.string() + " --threads -1 --out " + tmp.file("a"), "--threads"},
      {"demo --threads -1 --out " + tmp.file("d"), "--threads"},
  };
  for (const auto& [args, option] : cases) {
    CAPTURE(args);
    CHECK(test::run_tagalong(args, tmp.file("o.txt"), tmp.file("e.txt")) == 2);
    CHECK(test::read_text(tmp.file("e.txt")).find(option) != std::string::npos);
  }
}
