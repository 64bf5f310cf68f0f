// Tree re-rooting of the observation-branching tree solvers (POMCP, ABT):
// after a real step, keep the subtree under the executed action and
// observation and drop the rest.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "labecop/discretiser.hpp"

namespace labecop::tree_search {

// Copies the subtree of `tree` rooted at `new_root` breadth-first into `spare`
// (new ids in visit order, the new root is 0), swaps the two arenas and
// empties the spare one, so the arena in use never accumulates the discarded
// rest of the tree and both keep their allocations.
//
// The two solvers share the layout: nodes in parallel vectors, each node's
// action children in a block of num_actions slots (slot(node, a)), and the
// observation children of a slot in `branches`. What they store per node,
// block and slot differs, so a Tree supplies the copies through three hooks:
//   copy_node(src, from, to)   the per-node statistics of node `from` of src;
//   copy_block(src, from, to)  gives `to` its action block when it needs one,
//                              and returns whether src's node `from` has
//                              action children to copy (false: stop there);
//   copy_slot(src, from, to)   the per-(node, action) statistics, except the
//                              branches, which this function copies and renumbers.
template <class Tree>
void reroot(Tree& tree, Tree& spare, int new_root, int num_actions,
            std::vector<std::int32_t>& queue) {
  spare.clear();
  queue.clear();
  queue.push_back(new_root);
  int next_id = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int old_node = queue[head];
    const int id = spare.add_node();
    spare.copy_node(tree, old_node, id);
    if (!spare.copy_block(tree, old_node, id)) continue;
    for (int a = 0; a < num_actions; ++a) {
      const std::size_t from = tree.slot(old_node, a), to = spare.slot(id, a);
      spare.copy_slot(tree, from, to);
      ObservationBranches& branches = spare.branches[to];
      branches = tree.branches[from];
      for (int i = 0; i < branches.size(); ++i) {
        queue.push_back(branches.child(i));
        branches.set_child(i, next_id++);
      }
    }
  }
  std::swap(tree, spare);
  spare.clear();
}

}  // namespace labecop::tree_search
