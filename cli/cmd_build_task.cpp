#include "cli/commands.h"
#include "pipeline/build_plan.h"
#include "pipeline/build_task.h"

namespace lw::cli {

void add_build_task(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "build-task",
      "Run task I of a plan ('lenswave plan') into its part file. A task whose inputs (the tasks it needs) are\n"
      "not there yet exits non-zero saying which. Safe to rerun: every file is written to a temporary and renamed.");
  auto plan = std::make_shared<std::string>();
  auto task = std::make_shared<int>(0);
  cmd->add_option("PLAN", *plan, "The plan (JSON)")->required();
  cmd->add_option("I", *task, "The task's id (0-based)")->required();
  cmd->callback([=] {
    const BuildPlan p = read_build_plan(*plan);
    enter_plan_workdir(p);
    run_build_task(p, *task);
  });
}

}  // namespace lw::cli
