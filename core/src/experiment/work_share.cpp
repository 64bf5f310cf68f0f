#include "work_share.hpp"

#include <string>

#include "labecop/error.hpp"

namespace labecop::experiment_detail {

namespace {

// The point `name` picks: its index in plan order or its label.
std::size_t point_index(const ExperimentPlan& plan, const std::string& name) {
  for (std::size_t p = 0; p < plan.points.size(); ++p)
    if (plan.points[p].point_label() == name) return p;
  const bool digits = !name.empty() && name.find_first_not_of("0123456789") == std::string::npos;
  if (digits && name.size() < 10 && std::stoul(name) < plan.points.size()) return std::stoul(name);
  std::string labels;
  for (std::size_t p = 0; p < plan.points.size() && p < 4; ++p)
    labels += (p ? "; " : "") + plan.points[p].point_label();
  if (plan.points.size() > 4) labels += "; ...";
  throw Error(ErrorCode::not_found,
              "--point " + name + ": the experiment has no such sweep point (an index from 0 to " +
                  std::to_string(plan.points.size() - 1) +
                  " or a label: " + (labels.empty() ? "there is no sweep" : labels) + ")");
}

}  // namespace

WorkShare::WorkShare(const ExperimentPlan& plan, const RunOptions& options)
    : selected_points_(plan.points.size(), options.points.empty()),
      first_pair_(plan.points.size(), 0),
      shard_index_(options.shard_index),
      shard_count_(options.shard_count),
      run_from_(options.run_from),
      run_to_(options.run_to),
      partial_(!options.points.empty() || options.shard_count > 1 || options.run_from > 0 ||
               options.run_to >= 0) {
  if (shard_count_ < 1 || shard_index_ < 1 || shard_index_ > shard_count_)
    throw Error(ErrorCode::config, "--shard " + std::to_string(shard_index_) + "/" +
                                       std::to_string(shard_count_) +
                                       ": needs K/N with 1 <= K <= N");
  if (run_from_ < 0 || (run_to_ >= 0 && run_to_ <= run_from_))
    throw Error(ErrorCode::config, "--run-range " + std::to_string(run_from_) + ":" +
                                       std::to_string(run_to_) +
                                       ": needs A:B with 0 <= A < B (runs A to B - 1)");
  for (const std::string& name : options.points) selected_points_[point_index(plan, name)] = true;
  std::int64_t pairs = 0;
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    first_pair_[p] = pairs;
    if (selected_points_[p]) pairs += plan.points[p].experiment.runs;
  }
}

bool WorkShare::includes(std::size_t point, std::int64_t run) const {
  if (!selected_points_[point] || run < run_from_ || (run_to_ >= 0 && run >= run_to_)) return false;
  return (first_pair_[point] + run) % shard_count_ == shard_index_ - 1;
}

}  // namespace labecop::experiment_detail
