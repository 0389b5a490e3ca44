#include <cstdio>

#include "cli/commands.h"
#include "common/atomic_file.h"
#include "common/io_error.h"
#include "pipeline/build_plan.h"
#include "pipeline/store_merge.h"

namespace lw::cli {

void add_merge(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "merge",
      "Join stores of slice ranges (build --slices A-B) into one store, without recomputing; or, given a plan\n"
      "('lenswave merge PLAN.json', no -o), the part files of its tasks into the plan's output.");
  auto ins = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("STORES", *ins, "Range stores, in any order; or one plan (.json)")->required();
  cmd->add_option("-o,--output", *out, "Merged store (.lws or .exr, as the inputs); not with a plan");
  cmd->callback([=] {
    if (ins->size() == 1 && lower_extension((*ins)[0]) == "json") {
      if (!out->empty()) throw IoError(*out, "merge PLAN writes the plan's output: no -o");
      const BuildPlan plan = read_build_plan((*ins)[0]);
      enter_plan_workdir(plan);
      merge_plan(plan);
      return;
    }
    if (out->empty()) throw IoError((*ins)[0], "merge wants -o STORE (or one plan, PLAN.json)");
    refuse_output_over_input(*out, *ins);
    const MergeResult r = merge_stores(*ins, *out);
    if (r.slices != r.dataset_slices)
      std::fprintf(stderr, "lenswave: merge: note: %d of the dataset's %d slices present\n", r.slices, r.dataset_slices);
  });
}

}  // namespace lw::cli
