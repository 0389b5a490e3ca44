#include <cstdio>

#include "cli/commands.h"
#include "wavelet/balanced_scheme.h"
#include "wavelet/filter_set.h"

namespace lw::cli {

void add_filters(CLI::App& app) {
  auto* cmd = app.add_subcommand("filters", "List the filter sets with their source, widths and derived boundary scheme");
  cmd->callback([] {
    std::printf("%-21s %-5s %-45s %s\n", "name", "wa,wb", "source", "balanced scheme (level 1), exact int levels 8/16-bit");
    for (const FilterSet& f : filter_sets()) {
      const BalancedScheme& s = BalancedScheme::of(f);
      const auto lim = [](int v) { return v < 0 ? std::string("any") : std::to_string(v); };
      std::printf("%-21s %zu,%-3zu %-45s %s; exact %s/%s%s\n", f.name.c_str(), f.a.size(), f.b.size(),
                  f.source.c_str(), describe(s.level(1)).c_str(), lim(f.exact_levels_8bit).c_str(),
                  lim(f.exact_levels_16bit).c_str(), f.name == default_filter_name() ? "  (default)" : "");
    }
  });
}

}  // namespace lw::cli
