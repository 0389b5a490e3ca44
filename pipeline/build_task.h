// One task of a distributed build (`lenswave build-task PLAN I`; the plan:
// pipeline/build_plan.h). A "slices" task is build_store of its range; a
// "band" task reads its rows (and columns, for a block) plus halo (of the
// image at stage 0, or of the previous stage's coarse files), runs the
// streaming decomposers on that window from its first level and row, and
// keeps the tiles it owns in a tile part (store/tile_part.h) and, unless
// its stage is the last, its block of the coarse image in a coarse file. Everything is written to a temporary and
// renamed; the part file comes last, so its existence says the task is
// complete, and a rerun (after a kill) simply does the task again.
#pragma once
#include <string>

#include "pipeline/build_plan.h"

namespace lw {

// Throws IoError: a task outside the plan, a task it needs whose files are
// not there yet (one line naming the task and the file), bad input.
void run_build_task(const BuildPlan& plan, int task);

// The message for a plan task that is not complete, or "" when it is.
std::string missing_task_file(const PlanTask& t);

}  // namespace lw
