// LABECOP's kernels (core/src/solvers/labecop_kernels.hpp): the exp against libm, and
// the AVX2 and SSE2 paths bit-identical, alone and in a whole planning step.
#include "solvers/labecop_kernels.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "labecop/solvers/labecop.hpp"
#include "light_dark_1d/light_dark_1d.hpp"

using namespace labecop;

namespace {

// Restores the path the process started with.
struct IsaGuard {
  kernels::Isa saved = kernels::active_isa();
  ~IsaGuard() { kernels::set_isa(saved); }
};

// The AVX2 path is taken exactly when the CPU has AVX2. On a CPU without it,
// "avx2" falls back to the SSE2 path, so the comparisons below still check that
// the path in use is deterministic.
void expect_avx2_dispatch_matches_the_cpu() {
  const bool cpu_has_avx2 = __builtin_cpu_supports("avx2") != 0;
  EXPECT_EQ(kernels::set_isa(kernels::Isa::avx2),
            cpu_has_avx2 ? kernels::Isa::avx2 : kernels::Isa::portable);
}

std::int64_t ulps(double a, double b) {
  return std::abs(std::bit_cast<std::int64_t>(a) - std::bit_cast<std::int64_t>(b));
}

std::vector<double> exp_inputs() {
  std::vector<double> x;
  for (double v = -760.0; v <= 0.0; v += 0.0137) x.push_back(v);
  x.push_back(-std::numeric_limits<double>::infinity());
  x.push_back(-0.0);
  x.push_back(-745.2);
  x.push_back(kernels::kExpFloor);
  return x;
}

}  // namespace

TEST(LabecopKernels, ExpIsWithinTwoUlpsAndZeroBelowTheFloor) {
  IsaGuard guard;
  for (const kernels::Isa isa : {kernels::Isa::portable, kernels::Isa::avx2}) {
    kernels::set_isa(isa);
    const std::vector<double> x = exp_inputs();
    std::vector<double> y(x.size());
    kernels::exp_no_denormal(x.data(), x.size(), y.data());
    std::int64_t worst = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      ASSERT_NE(std::fpclassify(y[i]), FP_SUBNORMAL) << x[i];
      if (x[i] < kernels::kExpFloor) {
        ASSERT_EQ(y[i], 0.0) << x[i];
      } else {
        worst = std::max(worst, ulps(y[i], std::exp(x[i])));
      }
    }
    EXPECT_LE(worst, 2);
    EXPECT_EQ(y[x.size() - 3], 1.0);  // exp(-0) = 1 exactly
  }
}

TEST(LabecopKernels, Avx2AndSse2PathsAreBitIdentical) {
  IsaGuard guard;
  expect_avx2_dispatch_matches_the_cpu();
  Rng rng(3);
  const std::size_t n = 1003;  // not a multiple of the vector width
  std::vector<double> parent_logw(n), pred(3 * n), count(n), value(n);
  std::vector<std::uint32_t> parent(n);
  for (std::size_t k = 0; k < n; ++k) {
    parent_logw[k] = k % 97 == 0 ? -std::numeric_limits<double>::infinity() : -rng.uniform() * 900;
    parent[k] = static_cast<std::uint32_t>(rng.below(n));
    pred[3 * k] = rng.uniform() * 10;
    pred[3 * k + 1] = 0.5 + rng.uniform();
    pred[3 * k + 2] = -rng.uniform();
    count[k] = static_cast<double>(1 + rng.below(5));
    value[k] = rng.uniform() * 100 - 50;
  }
  const double o = 4.2;
  struct Out {
    std::vector<double> logw, w;
    double top = 0, wtot = 0, nplus = 0, wsum = 0, ssum = 0;
  };
  auto run = [&](kernels::Isa isa) {
    kernels::set_isa(isa);
    Out out{std::vector<double>(n), std::vector<double>(n)};
    out.top = kernels::gather_gaussian_logw(parent_logw.data(), parent.data(), pred.data(), 1, &o,
                                            n, out.logw.data());
    const auto t =
        kernels::exp_weights(out.logw.data(), out.top, count.data(), nullptr, n, out.w.data());
    out.wtot = t.wtot;
    out.nplus = t.nplus;
    kernels::action_sums(out.w.data(), parent.data(), count.data(), value.data(), n, out.wsum,
                         out.ssum);
    return out;
  };
  const Out a = run(kernels::Isa::avx2), b = run(kernels::Isa::portable);
  EXPECT_EQ(a.logw, b.logw);
  EXPECT_EQ(a.w, b.w);
  EXPECT_EQ(a.top, b.top);
  EXPECT_EQ(a.wtot, b.wtot);
  EXPECT_EQ(a.nplus, b.nplus);
  EXPECT_EQ(a.wsum, b.wsum);
  EXPECT_EQ(a.ssum, b.ssum);
  EXPECT_GT(a.wtot, 0.0);
}

TEST(LabecopKernels, PlanningIsBitIdenticalOnBothPaths) {
  IsaGuard guard;
  expect_avx2_dispatch_matches_the_cpu();
  LightDark1D m;
  Rng brng(4);
  const ParticleBelief belief = SirFilter(m, {300, 10.0}).initial_belief(brng);
  auto plan = [&](kernels::Isa isa) {
    kernels::set_isa(isa);
    LabecopOptions o;
    o.c = 20.0;
    LabecopPlanner p(m, o, 9);
    const int action = p.plan(belief, {0.0, 1500}, 60);
    std::vector<double> q{static_cast<double>(action)};
    for (int a = 0; a < m.num_actions(); ++a) {
      q.push_back(p.root_q(a));
      q.push_back(p.root_weight(a));
    }
    q.push_back(static_cast<double>(p.reweighted_entries()));
    return q;
  };
  const std::vector<double> avx2 = plan(kernels::Isa::avx2);
  const std::vector<double> sse2 = plan(kernels::Isa::portable);
  ASSERT_EQ(avx2.size(), sse2.size());
  for (std::size_t i = 0; i < avx2.size(); ++i)
    if (!(std::isnan(avx2[i]) && std::isnan(sse2[i]))) {
      EXPECT_EQ(avx2[i], sse2[i]) << i;
    }
}
