#include "labecop/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

using labecop::Rng;

TEST(Rng, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    EXPECT_NE(x, c.next_u64());
  }
}

TEST(Rng, KnownFirstValuesArePinned) {
  // The integer stream and uniform() use only integer arithmetic and an exact
  // scaling, so these values hold on every platform. Pinned so that a change
  // to the generator (and so to every result) is noticed.
  EXPECT_EQ(labecop::splitmix64(0), 0xe220a8397b1dcdafULL);  // the published reference
  EXPECT_EQ(labecop::derive_seed(1, 0), 0x3ed106de753c4c92ULL);
  Rng r(1);
  EXPECT_EQ(r.next_u64(), 0xc5883e370b0926c3ULL);
  EXPECT_EQ(r.next_u64(), 0x021b74b80f71f81cULL);
  EXPECT_EQ(r.next_u64(), 0x268df06749e5c8ceULL);
  Rng q(7);
  EXPECT_EQ(q.uniform(), 0x1.c634a14433422p-1);
  EXPECT_EQ(q.below(1000), 608u);
  EXPECT_EQ(q.below(3), 0u);
  EXPECT_EQ(q.integer(-5, 5), -4);
  Rng r2(1);
  const double u = Rng(1).uniform();
  EXPECT_EQ(u, static_cast<double>(r2.next_u64() >> 11) * 0x1.0p-53);
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(7);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    su += r.uniform();
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.015);
}

TEST(Rng, IntegerIsInclusiveAndUnbiased) {
  Rng r(3);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 30000; ++i) {
    const auto k = r.integer(-1, 1);
    ASSERT_GE(k, -1);
    ASSERT_LE(k, 1);
    ++counts[k + 1];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(Rng, DerivedSeedsDiffer) {
  EXPECT_NE(labecop::derive_seed(1, 0), labecop::derive_seed(1, 1));
  EXPECT_NE(labecop::derive_seed(1, 0), labecop::derive_seed(2, 0));
  EXPECT_EQ(labecop::derive_seed(5, 9), labecop::derive_seed(5, 9));
}
