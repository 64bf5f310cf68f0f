// LABECOP on LightDark1D at a fixed episode budget over 100 seeded runs (the
// first 30 are labecop_light_dark_test.cpp's). Minutes of CPU: ctest label
// "slow", skip with `ctest -LE slow`.
#include "labecop_light_dark_runs.hpp"

TEST(LabecopLightDarkSlow, BeatsEveryOpenLoopPolicyOver100Runs) {
  labecop::light_dark_runs::expect_beats_every_open_loop_policy(100);
}
