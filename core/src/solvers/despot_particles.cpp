#include "despot_particles.hpp"

#include <algorithm>

namespace labecop {

void DespotParticleStore::reset(std::size_t state_dim, std::size_t min_block) {
  blocks_.clear();
  state_dim_ = std::max<std::size_t>(state_dim, 1);
  block_size_ = std::max<std::size_t>(min_block, std::size_t{1} << 14);
  used_ = 0;
}

std::size_t DespotParticleStore::allocate(std::size_t count) {
  // A node never straddles two blocks: skip the rest of a block that is too short.
  if (used_ % block_size_ + count > block_size_) used_ = (used_ / block_size_ + 1) * block_size_;
  const std::size_t block = used_ / block_size_;
  while (blocks_.size() <= block)
    blocks_.push_back({std::make_unique_for_overwrite<double[]>(block_size_ * state_dim_),
                       std::make_unique_for_overwrite<std::int32_t[]>(block_size_)});
  const std::size_t begin = used_;
  used_ += count;
  return begin;
}

}  // namespace labecop
