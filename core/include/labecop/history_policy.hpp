// A policy over the action–observation history: the "preferred actions" of
// POMCP's domain knowledge (Silver & Veness 2010, §"Domain knowledge";
// docs/solvers.md §POMCP.5). POMCP uses it, when asked to, in two places: in
// rollouts (a uniformly random preferred action) and as a tree prior (a new
// node's preferred actions start with n_init visits of value v_init).
#pragma once

#include <span>

namespace labecop {

// The history is summarised in a fixed-length row of doubles that the policy
// itself keeps up to date, so a solver can carry it along a simulation without
// storing the history. A summary may hold only what the agent knows: the
// policy never sees a state.
class HistoryPolicy {
 public:
  virtual ~HistoryPolicy() = default;
  virtual int summary_size() const = 0;
  // The summary of the empty history, at the start of a real episode.
  virtual void start(std::span<double> summary) const = 0;
  // Appends one step, action then observation, to the summarised history.
  virtual void extend(std::span<double> summary, int action, std::span<const double> o) const = 0;
  // Writes the preferred actions after this history into `out` (room for
  // num_actions() entries) and returns how many; 0 means "no preference".
  virtual int preferred_actions(std::span<const double> summary, std::span<int> out) const = 0;
  // Writes the actions worth trying at all after this history (e.g. no move
  // into a wall) into `out` and returns how many; 0, the default, means "every
  // action" (docs/solvers.md §POMCP.5).
  virtual int legal_actions(std::span<const double> /*summary*/, std::span<int> /*out*/) const {
    return 0;
  }
};

}  // namespace labecop
