#include "tag/preferred_actions.hpp"

#include "tag/tag.hpp"

namespace labecop {

TagPreferredActions::TagPreferredActions(int num_cells, std::vector<int> next_cell)
    : num_cells_(num_cells), next_cell_(std::move(next_cell)) {}

void TagPreferredActions::start(std::span<double> summary) const {
  summary[0] = -1.0;
  summary[1] = 0.0;
}

void TagPreferredActions::extend(std::span<double> summary, int action,
                                 std::span<const double> o) const {
  const bool same_cell = static_cast<int>(o[0]) == num_cells_;
  summary[1] = same_cell ? 1.0 : 0.0;
  if (!same_cell) {
    summary[0] = o[0];  // the robot sees its own cell
  } else if (summary[0] >= 0.0 && action != Tag::kTag) {
    summary[0] =
        next_cell_[static_cast<std::size_t>(summary[0]) * 4 + static_cast<std::size_t>(action)];
  }
}

int TagPreferredActions::preferred_actions(std::span<const double> summary,
                                           std::span<int> out) const {
  if (summary[1] != 0.0) {
    out[0] = Tag::kTag;
    return 1;
  }
  const int rob = static_cast<int>(summary[0]);
  int n = 0;
  for (int d = 0; d < 4; ++d)
    if (rob < 0 || next_cell_[static_cast<std::size_t>(rob * 4 + d)] != rob)
      out[static_cast<std::size_t>(n++)] = d;
  return n;
}

}  // namespace labecop
