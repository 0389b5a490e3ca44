#include <cstdio>

#include "cli/commands.h"
#include "common/atomic_file.h"
#include "pipeline/store_merge.h"

namespace lw::cli {

void add_merge(CLI::App& app) {
  auto* cmd = app.add_subcommand("merge", "Join stores of slice ranges (build --slices A-B) into one store, without recomputing");
  auto ins = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("STORES", *ins, "Range stores, in any order")->required();
  cmd->add_option("-o,--output", *out, "Merged store (.lws or .exr, as the inputs)")->required();
  cmd->callback([=] {
    refuse_output_over_input(*out, *ins);
    const MergeResult r = merge_stores(*ins, *out);
    if (r.slices != r.dataset_slices)
      std::fprintf(stderr, "lenswave: merge: note: %d of the dataset's %d slices present\n", r.slices, r.dataset_slices);
  });
}

}  // namespace lw::cli
