// Strict parsing of the numbers users type: out-of-range, non-finite or
// trailing-garbage values are one-line errors, never wrapped or ignored.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace lw::cli {

// A CLI11 check that the value is a finite number within [lo, hi]
// (CLI::Range lets NaN through: every comparison with it is false).
CLI::Validator finite_range(double lo, double hi);

// Parses "X,Y" (the --at option) as two ints; false when it is not exactly that.
bool parse_pair(const std::string& s, int* x, int* y);

// CLI11's parse error as one line: "lenswave: CMD: MESSAGE (see 'lenswave CMD --help')".
std::string one_line_usage_error(const std::string& command, const CLI::Error& e);

}  // namespace lw::cli
