// LABECOP on LightDark1D at a fixed episode budget over 30 seeded runs; the
// 100-run version is labecop_light_dark_slow_test.cpp (ctest label "slow").
#include "labecop_light_dark_runs.hpp"

TEST(LabecopLightDark, BeatsEveryOpenLoopPolicyAtAFixedBudget) {
  labecop::light_dark_runs::expect_beats_every_open_loop_policy(30);
}
