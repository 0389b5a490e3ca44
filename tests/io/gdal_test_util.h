// What the GDAL tests share: GDAL's own command-line tools, required (CI
// installs them; a missing one fails the test, never skips it) and run.
#pragma once
#include <gtest/gtest.h>

#include <string>

#include "tests/test_util.h"

namespace lw::test {

// Fails the test unless `tool` (gdalinfo, gdalbuildvrt, ...) is on PATH.
inline void need_tool(const std::string& tool) {
  ASSERT_EQ(run_command("command -v " + tool).first, 0) << tool << " is missing: install gdal-bin (tools/install_deps.sh)";
}

// Runs a shell command; fails the test with its output if it fails.
inline void run_ok(const std::string& cmd) {
  const auto r = run_command(cmd);
  ASSERT_EQ(r.first, 0) << cmd << ": " << r.second;
}

}  // namespace lw::test
