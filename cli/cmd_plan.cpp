#include <cstdio>

#include "cli/commands.h"
#include "common/atomic_file.h"
#include "common/io_error.h"
#include "pipeline/build_plan.h"

namespace lw::cli {

void add_plan(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "plan",
      "Plan a distributed build: write a JSON plan of tasks (bands of an image's rows or blocks of its rows and\n"
      "columns, in stages; slice ranges of a stack; or both) that 'lenswave build-task PLAN I' runs anywhere and\n"
      "'lenswave merge PLAN' joins into the store 'build' would write, byte for byte. Part files go to STORE.parts/.");
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto plan_file = std::make_shared<std::string>();
  auto tasks = std::make_shared<int>(1);
  auto min_samples = std::make_shared<long long>(lw::kDefaultMinTaskSamples);
  auto o = std::make_shared<PlanOptions>();
  cmd->add_option("INPUT", *inputs, "Image(s), folder, glob, multi-page TIFF, NIfTI or raw file (as for build)")->required();
  cmd->add_option("-o,--output", *out, "The store the merge writes (.lws or .exr)")->required();
  cmd->add_option("--tasks", *tasks, "Tasks a stage (at most; an image splits into bands of tile rows, or blocks of tiles)")
      ->required()
      ->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--min-task-samples", *min_samples,
                  "The least work a task gets, in samples (pixels times channels): fewer, larger tasks where --tasks\n"
                  "asks for more than the work justifies (each task process costs ~0.05 s to start). 0: --tasks alone")
      ->default_val(lw::kDefaultMinTaskSamples)
      ->check(CLI::Range(0LL, 1LL << 50));
  cmd->add_option("--plan", *plan_file, "Where the plan goes (default: STORE.plan.json)");
  cmd->add_option("--codec", o->codec, "As for build")->check(CLI::IsMember({"lw", "exr"}));
  cmd->add_option("--transform", o->transform, "As for build")->check(CLI::IsMember({"integer", "float"}));
  cmd->add_option("--color", o->color, "As for build")->check(CLI::IsMember({"rct", "ycocg-r", "none"}));
  cmd->add_option("--filter", o->filter, "As for build");
  cmd->add_option("--levels", o->levels, "As for build")->check(CLI::Range(1, 30));
  cmd->add_option("--fit", o->fit, "As for build")->check(CLI::IsMember({"pad", "resample"}));
  cmd->add_option("--layout", o->layout, "As for build")->check(CLI::IsMember({"balanced", "standard", "nonstandard"}));
  cmd->add_option("--tile-size", o->tile_size, "As for build")->check(CLI::Range(8, 4096));
  cmd->add_option("--compression", o->compression, "As for build")->check(CLI::IsMember({"zip", "zips", "piz", "none"}));
  cmd->add_option("--raw", o->raw, "As for build");
  cmd->add_option("--threads", o->threads, "Slices a slice-range task builds at once (default: all cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--spacing", o->spacing, "As for build");
  cmd->add_flag("--allow-nonfinite", o->allow_nonfinite, "As for build");
  cmd->callback([=] {
    const std::string path = plan_file->empty() ? *out + ".plan.json" : *plan_file;
    refuse_output_over_input(path, *inputs);
    const BuildPlan plan = make_build_plan(*inputs, *out, *o, *tasks, *min_samples);
    write_build_plan(plan, path);
    std::fprintf(stderr, "%s: %zu task(s) in %d stage(s)\n", path.c_str(), plan.tasks.size(), plan.stages);
  });
}

}  // namespace lw::cli
