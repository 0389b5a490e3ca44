// Joins stores built from slice ranges (`build --slices A-B`) into one
// store, copying the compressed tiles as they are: nothing is recomputed, so
// a batch scheduler can spread a huge stack over machines.
#pragma once
#include <string>
#include <vector>

namespace lw {

struct MergeResult {
  int slices = 0;         // slices in the merged store
  int dataset_slices = 0; // slices the dataset has (a merge may be partial)
};

// Inputs in any order; they must share filter, levels, size, channels,
// tiles and compression, and no slice may appear twice. Atomic. Throws IoError.
MergeResult merge_stores(const std::vector<std::string>& inputs, const std::string& out);

struct BuildPlan;
// The final store of a distributed build (pipeline/build_plan.h) at the
// plan's output: every task's part file must be there (IoError naming the
// first that is not); slice-range parts are copied part by part, band
// parts tile by tile, coded tiles as they are. Atomic.
MergeResult merge_plan(const BuildPlan& plan);

}  // namespace lw
