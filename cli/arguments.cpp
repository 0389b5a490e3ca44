#include "cli/arguments.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace lw::cli {

CLI::Validator finite_range(double lo, double hi) {
  const std::string range = "a number within " + CLI::detail::to_string(lo) + ".." + CLI::detail::to_string(hi);
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) return "wants " + range + ", got '" + s + "'";
        return {};
      },
      range);
}

bool parse_pair(const std::string& s, int* x, int* y) {
  const size_t comma = s.find(',');
  if (comma == std::string::npos) return false;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  auto a = std::from_chars(b, b + comma, *x);
  if (a.ec != std::errc() || a.ptr != b + comma) return false;
  auto c = std::from_chars(b + comma + 1, e, *y);
  return c.ec == std::errc() && c.ptr == e;
}

std::string one_line_usage_error(const std::string& command, const CLI::Error& e) {
  std::string what = e.what();
  for (char& ch : what)
    if (ch == '\n') ch = ' ';
  while (!what.empty() && what.back() == ' ') what.pop_back();
  const std::string cmd = command.empty() ? "" : command + " ";
  return "lenswave: " + (command.empty() ? std::string() : command + ": ") + what + " (see 'lenswave " + cmd + "--help')";
}

int edit_distance(const std::string& a, const std::string& b) {
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (size_t i = 1; i <= n; ++i)
    for (size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string unknown_command_error(const CLI::App& app, const std::string& word) {
  if (word.empty() || word[0] == '-') return {};
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->check_name(word)) return {};
    names.push_back(sub->get_name());
  }
  std::sort(names.begin(), names.end());
  const int close = word.size() <= 4 ? 1 : 2;
  std::string best;
  int best_distance = 0;
  for (const std::string& name : names) {
    const int d = edit_distance(word, name);
    const bool prefix = word.size() >= 2 && name.compare(0, word.size(), word) == 0;
    if ((d <= close || prefix) && (best.empty() || d < best_distance)) best = name, best_distance = d;
  }
  const std::string head = "lenswave: unknown command '" + word + "'";
  if (!best.empty()) return head + "; did you mean '" + best + "'?";
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
  return head + "; the commands are " + list + " (see 'lenswave --help')";
}

}  // namespace lw::cli
