#include "store/remote/read_planner.h"

#include <algorithm>

namespace lw {

std::vector<Span> plan_requests(std::vector<Span> need, uint64_t merge_gap, uint64_t max_request) {
  need.erase(std::remove_if(need.begin(), need.end(), [](const Span& s) { return s.end <= s.first; }), need.end());
  std::sort(need.begin(), need.end(), [](const Span& a, const Span& b) { return a.first < b.first; });
  std::vector<Span> out;
  for (const Span& s : need) {
    Span piece = s;
    if (!out.empty()) {
      Span& last = out.back();
      if (piece.end <= last.end) continue;  // inside the last request
      if (piece.first <= last.end + merge_gap && piece.end - last.first <= max_request) {
        last.end = piece.end;
        continue;
      }
      if (piece.first < last.end) piece.first = last.end;  // overlaps a full request: the rest only
    }
    // A range larger than a request: split.
    while (piece.size() > max_request) {
      out.push_back({piece.first, piece.first + max_request});
      piece.first += max_request;
    }
    out.push_back(piece);
  }
  return out;
}

}  // namespace lw
