// The plan of a distributed build (`lenswave plan`): the one-machine build
// of pipeline/store_build.h cut into tasks that separate machines run
// (`lenswave build-task PLAN I`, pipeline/build_task.h) and that `lenswave
// merge PLAN` (pipeline/store_merge.h) joins into the very store `build`
// would have written.
//
// Two kinds of task:
//  - "slices": slices A-B of a stack, built whole by build_store into their
//    own store (the --slices build); stacks of at least --tasks slices, and
//    builds with no band cut (--fit resample, other layouts: each of their
//    slices streams, in bounded memory, on one task).
//  - "band": rows row0..row1-1 (and columns col0..col1-1: a block) of one
//    slice at one stage. The transform is local, so a band's tiles come out
//    exact from its rows plus a halo (read0..read1-1, found by running the
//    decomposer dry on a narrow image) and its columns plus a halo
//    (read_col0..read_col1-1, found by the same dry run on the transposed
//    sizes: heightwise and widthwise steps are the same 1D kernel, and a
//    block runs the decomposers on its window of columns, whose outputs
//    away from the window's cut edges are the whole image's). Stage 0
//    reads the image and does levels 1..d; it keeps its block of the
//    level-d coarse image in a coarse file (int32, or float32 for the float
//    transform), which the bands of stage 1 read, and so on; once the
//    coarse image is no bigger than one task's share, one task does the
//    remaining levels. A band owns whole tiles only: its edges are
//    multiples of tile_size * 2^d rows and columns, and a level ends a
//    stage only where its coarse image is tile-aligned; a level that is
//    not stays in the stage that does the rest. A stage splits into a grid
//    of R x C blocks: the most tasks its share allows, and of those the
//    grid with the shortest cuts (the halo's samples: (R-1) * width +
//    (C-1) * height), so tall images get bands, wide ones columns, big
//    counts near-square blocks (stage 0 of a source that decodes whole
//    rows for any window of columns, SliceSource::column_windows false,
//    gets rows alone where they give as many tasks: each column block
//    would decode every row of its band); d is the depth whose stage ends soonest
//    (the largest block's window, whose halo grows as 2^d, plus the next
//    stage's work). Band parts are tile parts (store/tile_part.h) of the
//    output's format: for an OpenEXR store, OpenEXR files of packed tiles,
//    which merge writes in the order the one-machine build writes them
//    (pipeline/streaming_tile_order.h); stage 0 reads its rows twice there,
//    since an OpenEXR header (the value range) goes first.
//
// The plan is JSON (version 1):
//   {"version": 1, "workdir": "/abs", "output": "...", "inputs": [...],
//    "options": {build options as the command line words them}, "stages": K,
//    "slices": S, "tasks": [{"id": i, "stage": s, "kind": "band"|"slices",
//      "slices": [A, B],                                  (both kinds)
//      "levels": [first, last], "rows": [row0, row1],      (band: rows of the
//      "read_rows": [read0, read1],                         level first-1 image)
//      "cols": [col0, col1], "read_cols": [r0, r1],        (band split in
//                                                           columns; absent:
//                                                           the whole width)
//      "coarse_file": "...",                               (band, not last stage)
//      "part_file": "...", "needs": [ids]}]}
// Inputs and the output are as given on plan's command line, relative to
// `workdir` (where plan ran); part and coarse files are absolute, in
// OUTPUT.parts/. Tasks are listed stage by stage; a task needs only tasks
// of the stage before.
#pragma once
#include <string>
#include <vector>

#include "pipeline/store_build.h"

namespace lw {

// The build options a plan carries, as the command line words them (the
// words build-task parses again, exactly as `build` does).
struct PlanOptions {
  std::string filter, fit = "pad", layout = "balanced", compression = "zip", codec, transform, color, raw, spacing;
  int levels = -1, tile_size = 64, threads = 0;
  bool allow_nonfinite = false;
};

struct PlanTask {
  int id = 0, stage = 0;
  std::string kind;  // "band" | "slices"
  int first_slice = 0, last_slice = 0;
  int first_level = 1, last_level = 1;  // band
  int row0 = 0, row1 = 0, read0 = 0, read1 = 0;  // band
  // Band: columns of the level first-1 image; col1 == 0: the whole width.
  int col0 = 0, col1 = 0, read_col0 = 0, read_col1 = 0;
  std::string coarse_file;  // band of a stage that is not the last: empty otherwise
  std::string part_file;
  std::vector<int> needs;
};

struct BuildPlan {
  int version = 1;
  std::string workdir, output;
  std::vector<std::string> inputs;
  PlanOptions options;
  int stages = 1, slices = 1;
  std::vector<PlanTask> tasks;
};

// The options as build_store takes them. Throws IoError naming `out`.
StoreBuildOptions store_build_options(const PlanOptions& o, const std::string& out);
// The inputs' slice source (--raw from the options).
std::unique_ptr<SliceSource> open_plan_inputs(const BuildPlan& plan);

// The least work a task is given by default, in samples (pixels times
// channels) of its stage's input: a task process costs a fixed ~0.05 s of
// CPU (loading the program and its libraries, twice: see
// cli/huge_page_heap.h), and 32 Mi samples (a 5793x5793 gray image) take
// about 1.5 s, so starting costs at most a few percent.
constexpr long long kDefaultMinTaskSamples = 1LL << 25;

// Plans a build of `inputs` into `output` in at most `tasks` tasks a stage,
// and fewer where the work is small: a slice splits into bands only into
// as many as give each band at least `min_task_samples` samples of the
// slice (stage 0), and a stack into as many slice ranges as give each at
// least that many samples (0: no minimum, --tasks alone decides).
// Reads the inputs' headers only. Throws IoError.
BuildPlan make_build_plan(const std::vector<std::string>& inputs, const std::string& output, const PlanOptions& o,
                          int tasks, long long min_task_samples = kDefaultMinTaskSamples);

// Makes the plan's workdir the current folder, so that its relative
// inputs and output (and the sources the headers name) are the ones plan
// saw. Throws IoError.
void enter_plan_workdir(const BuildPlan& plan);

// JSON, and back. read_build_plan throws IoError naming the file.
std::string build_plan_json(const BuildPlan& plan);
void write_build_plan(const BuildPlan& plan, const std::string& path);  // atomic
BuildPlan read_build_plan(const std::string& path);

// The rows halo a band needs: the largest read0 <= row0 and smallest read1
// >= row1 from which the decomposer of levels first..last of an image h
// rows high (level first - 1) emits every output of rows row0..row1-1 (and
// their coarse rows at the last level), for the integer or float transform.
void band_read_rows(const BalancedScheme& scheme, bool integer, int width, int height, int first_level, int levels,
                    int row0, int row1, int* read0, int* read1);

}  // namespace lw
