// The read planner: the byte ranges one decode batch needs (a window with
// its filter margins, a context, a slice step) turned into few requests.
// Ranges are sorted by offset; neighbours closer than `merge_gap` share a
// request (the gap's bytes are cheaper than a round trip); no request
// exceeds `max_request` unless one range alone does, which is then split.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace lw {

// Bytes [first, end) of the file.
struct Span {
  uint64_t first = 0, end = 0;
  uint64_t size() const { return end - first; }
};

// Requests covering every span of `need` (any order, overlaps allowed), in
// offset order, each at most `max_request` bytes (> 0), none overlapping.
std::vector<Span> plan_requests(std::vector<Span> need, uint64_t merge_gap, uint64_t max_request);

}  // namespace lw
