#include "solvers/despot_particles.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace labecop {
namespace {

TEST(DespotParticleStore, NodesAreContiguousInOneBlockAndNeverMove) {
  DespotParticleStore store;
  store.reset(3, 10000);  // blocks of 2^14 = 16384 particles
  const std::size_t a = store.allocate(10000);
  double* a_states = store.states(a);
  a_states[3 * 9999 + 2] = 7.0;
  store.scenarios(a)[9999] = 42;
  // 10000 + 10000 > 16384: the second node starts the next block.
  const std::size_t b = store.allocate(10000);
  EXPECT_EQ(a, 0u);
  EXPECT_EQ(b, 16384u);
  EXPECT_EQ(store.states(b + 1) - store.states(b), 3);
  const std::size_t c = store.allocate(6000);  // fits after b
  EXPECT_EQ(c, 26384u);
  EXPECT_EQ(store.states(a), a_states);  // earlier nodes stay in place
  EXPECT_EQ(a_states[3 * 9999 + 2], 7.0);
  EXPECT_EQ(store.scenarios(a)[9999], 42);
}

TEST(DespotParticleStore, ClearReusesTheBlocks) {
  DespotParticleStore store;
  store.reset(2, 1);
  const double* first = store.states(store.allocate(100));
  EXPECT_EQ(store.allocate(16300), 16384u);  // longer than the rest of the block: a new one
  store.clear();
  EXPECT_EQ(store.allocate(5), 0u);
  EXPECT_EQ(store.states(0), first);
}

}  // namespace
}  // namespace labecop
