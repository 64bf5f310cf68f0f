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
  const std::size_t blocks = (n + kernels::kPredLanes - 1) / kernels::kPredLanes;
  std::vector<double> parent_logw(n), pred(blocks * kernels::pred_block(1), 0.0), count(n),
      value(n), ended(n);
  std::vector<std::uint32_t> parent(n), ended_cls;
  for (std::size_t k = 0; k < n; ++k) {
    parent_logw[k] = k % 97 == 0 ? -std::numeric_limits<double>::infinity() : -rng.uniform() * 900;
    parent[k] = static_cast<std::uint32_t>(rng.below(n));
    double* p = pred.data() + (k / 4) * kernels::pred_block(1) + k % 4;
    p[0] = rng.uniform() * 10;
    p[4] = 0.5 + rng.uniform();
    p[8] = -rng.uniform();
    count[k] = static_cast<double>(1 + rng.below(5));
    value[k] = rng.uniform() * 100 - 50;
    if (k % 7 == 0) {
      ended[k] = static_cast<double>(1 + rng.below(3));
      ended_cls.push_back(static_cast<std::uint32_t>(k));
    }
  }
  const double o = 4.2;
  struct Out {
    std::vector<double> logw;
    double top = 0;
    kernels::ClassSums counted, unit, end, counted2, unit2;
  };
  auto run = [&](kernels::Isa isa) {
    kernels::set_isa(isa);
    Out out;
    out.logw.resize(n);
    out.top = kernels::gather_gaussian_logw(parent_logw.data(), parent.data(), pred.data(), 1, &o,
                                            n, out.logw.data());
    out.counted = kernels::action_sums(out.logw.data(), out.top, parent.data(), count.data(),
                                       value.data(), n);
    out.unit =
        kernels::action_sums(out.logw.data(), out.top, parent.data(), nullptr, value.data(), n);
    // The two-pass form: the same bits.
    std::vector<double> w(n);
    kernels::exp_weights(out.logw.data(), out.top, n, w.data());
    out.counted2 = kernels::weighted_sums(w.data(), parent.data(), count.data(), value.data(), n);
    out.unit2 = kernels::weighted_sums(w.data(), parent.data(), nullptr, value.data(), n);
    out.end = kernels::ended_sums(out.logw.data(), out.top, ended_cls.data(), ended.data(),
                                  ended_cls.size());
    return out;
  };
  const Out a = run(kernels::Isa::avx2), b = run(kernels::Isa::portable);
  EXPECT_EQ(a.logw, b.logw);
  EXPECT_EQ(a.top, b.top);
  for (const auto& [x, y] : {std::pair{a.counted, b.counted},
                             {a.unit, b.unit},
                             {a.end, b.end},
                             {a.counted, a.counted2},
                             {a.unit, a.unit2},
                             {a.counted, b.counted2}}) {
    EXPECT_EQ(x.wsum, y.wsum);
    EXPECT_EQ(x.ssum, y.ssum);
    EXPECT_EQ(x.finite, y.finite);
    EXPECT_GT(x.wsum, 0.0);
  }
  // The kernels against a scalar loop over the same weights (the exp is checked above).
  for (std::size_t k = 0; k < n; ++k) {
    const double* p = pred.data() + (k / 4) * kernels::pred_block(1) + k % 4;
    const double z = (o - p[0]) * p[4];
    ASSERT_EQ(a.logw[k], parent_logw[parent[k]] + (p[8] - 0.5 * (0.0 + z * z))) << k;
  }
  std::vector<double> w(n), shifted(n);
  for (std::size_t k = 0; k < n; ++k) shifted[k] = a.logw[k] - a.top;
  kernels::exp_no_denormal(shifted.data(), n, w.data());
  double ws = 0, wc = 0, ss = 0, fin = 0, fin_c = 0, we = 0, fe = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t p = parent[k];
    ws += w[p];
    wc += w[p] * count[k];
    ss += w[p] * value[k];
    fin += a.logw[p] > -std::numeric_limits<double>::infinity() ? 1.0 : 0.0;
    fin_c += a.logw[p] > -std::numeric_limits<double>::infinity() ? count[k] : 0.0;
  }
  for (const std::uint32_t j : ended_cls) {
    we += w[j] * ended[j];
    fe += a.logw[j] > -std::numeric_limits<double>::infinity() ? ended[j] : 0.0;
  }
  EXPECT_NEAR(a.unit.wsum, ws, 1e-12 * ws);
  EXPECT_NEAR(a.counted.wsum, wc, 1e-12 * wc);
  EXPECT_NEAR(a.counted.ssum, ss, 1e-12 * std::abs(ss) + 1e-12);
  EXPECT_NEAR(a.unit.ssum, ss, 1e-12 * std::abs(ss) + 1e-12);
  EXPECT_EQ(a.unit.finite, fin);
  EXPECT_EQ(a.counted.finite, fin_c);
  EXPECT_NEAR(a.end.wsum, we, 1e-12 * we);
  EXPECT_EQ(a.end.finite, fe);
  EXPECT_EQ(a.end.ssum, 0.0);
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
