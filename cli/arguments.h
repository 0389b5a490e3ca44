// Strict parsing of what users type: out-of-range, non-finite or
// trailing-garbage numbers are one-line errors, never wrapped or ignored,
// and a mistyped command is named with the closest real one.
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

// For `lenswave WORD ...`: empty when WORD is one of app's commands (or an
// option), else the one-line error "lenswave: unknown command 'WORD'; did you
// mean 'CMD'?" naming the closest command (edit distance with transpositions
// at most 1 for words of up to 4 letters, 2 for longer ones, or WORD a
// prefix of it), or listing the commands when none is close. CLI11 alone
// would answer "A subcommand is required", which names neither.
std::string unknown_command_error(const CLI::App& app, const std::string& word);

// Edit distance of a and b counting an adjacent transposition as one edit
// (optimal string alignment): "recontruct" -> "reconstruct" is 1.
int edit_distance(const std::string& a, const std::string& b);

}  // namespace lw::cli
