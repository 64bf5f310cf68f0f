// Storage of DESPOT's particles (states and scenario ids) for the belief
// nodes of one tree. Blocks of fixed size are never moved or zero-filled and
// are kept across trees, so a node's particles stay in place and a growing
// tree costs no reallocation copies (docs/solvers.md §DESPOT.8).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace labecop {

class DespotParticleStore {
 public:
  // Blocks hold max(min_block, 2^14) particles of state_dim values; forgets all particles.
  void reset(std::size_t state_dim, std::size_t min_block);
  // Forgets all particles, keeping the blocks.
  void clear() { used_ = 0; }
  // Room for `count` contiguous particles, count <= the block size (DESPOT's
  // nodes hold at most K); returns the index of the first.
  std::size_t allocate(std::size_t count);
  double* states(std::size_t begin) {
    return blocks_[begin / block_size_].states.get() + (begin % block_size_) * state_dim_;
  }
  std::int32_t* scenarios(std::size_t begin) {
    return blocks_[begin / block_size_].scenarios.get() + begin % block_size_;
  }

 private:
  struct Block {
    std::unique_ptr<double[]> states;
    std::unique_ptr<std::int32_t[]> scenarios;
  };
  std::vector<Block> blocks_;
  std::size_t state_dim_ = 1, block_size_ = 1, used_ = 0;
};

}  // namespace labecop
