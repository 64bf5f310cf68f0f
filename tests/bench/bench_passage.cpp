// Passage model costs: generative steps/s, log Z evaluations/s (single and
// batched), the leaf estimates, and building a model (its exact lane tables).
#include <benchmark/benchmark.h>

#include <vector>

#include "labecop/belief.hpp"
#include "passage/passage.hpp"

using namespace labecop;

namespace {

constexpr std::size_t kStates = 1024;

std::vector<double> prior_states(const Passage& m, std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  const auto dim = static_cast<std::size_t>(m.state_dim());
  std::vector<double> states(n * dim);
  for (std::size_t i = 0; i < n; ++i) m.sample_initial_state(rng, {states.data() + i * dim, dim});
  return states;
}

// Random actions from the prior, restarting a state when it terminates.
void BM_PassageStep(benchmark::State& state) {
  Passage m;
  const auto dim = static_cast<std::size_t>(m.state_dim());
  std::vector<double> states = prior_states(m, kStates, 1), next(dim), o(3);
  Rng rng(2);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::span<double> s(states.data() + i * dim, dim);
    const int a = static_cast<int>(rng.below(4));
    const StepResult r = m.step(s, a, rng, next, o);
    if (r.terminal)
      m.sample_initial_state(rng, s);
    else
      std::copy(next.begin(), next.end(), s.begin());
    benchmark::DoNotOptimize(o.data());
    i = (i + 1) % kStates;
  }
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PassageObsLogDensity(benchmark::State& state) {
  Passage m;
  const auto dim = static_cast<std::size_t>(m.state_dim());
  const std::vector<double> states = prior_states(m, kStates, 3);
  const std::vector<double> o{2.5, 2.1, 2.9};
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.obs_log_density({states.data() + i * dim, dim}, Passage::kScan, o));
    i = (i + 1) % kStates;
  }
  state.counters["logZ/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PassageObsLogDensityBatch(benchmark::State& state) {
  Passage m;
  const std::vector<double> states = prior_states(m, kStates, 4);
  const std::vector<double> o{2.5, 2.1, 2.9};
  std::vector<double> out(kStates);
  for (auto _ : state) {
    m.obs_log_density_batch(states, Passage::kScan, o, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["logZ/s"] = benchmark::Counter(static_cast<double>(state.iterations() * kStates),
                                                benchmark::Counter::kIsRate);
}

void BM_PassageLaneHeuristic(benchmark::State& state) {
  Passage m;
  std::vector<double> s = prior_states(m, 1, 5);
  s[1] = 1.5;
  for (auto _ : state) benchmark::DoNotOptimize(m.heuristic(s, Passage::kForward, 2));
}

// The lane_rollout leaf: the prior's lane policy walked on each state's own obstacles.
void BM_PassageLaneRollout(benchmark::State& state) {
  PassageConfig c;
  c.leaf = PassageLeaf::lane_rollout;
  Passage m(c);
  const auto dim = static_cast<std::size_t>(m.state_dim());
  const std::vector<double> states = prior_states(m, kStates, 6);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.heuristic({states.data() + i * dim, dim}, Passage::kForward, 2));
    i = (i + 1) % kStates;
  }
}

void BM_PassageFullyObservedValue(benchmark::State& state) {
  Passage m;
  const auto dim = static_cast<std::size_t>(m.state_dim());
  const std::vector<double> states = prior_states(m, kStates, 6);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.fully_observed_value({states.data() + i * dim, dim}));
    i = (i + 1) % kStates;
  }
}

// One leaf after FORWARD, SCAN, RIGHT over `range(0)` distinct root particles.
void BM_PassagePathBeliefLeaf(benchmark::State& state) {
  PassageConfig c;
  c.leaf = PassageLeaf::lane_path_belief;
  Passage m(c);
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto dim = static_cast<std::size_t>(m.state_dim());
  const std::vector<double> states = prior_states(m, n, 7);
  ParticleBelief root(m.state_dim());
  for (std::size_t i = 0; i < n; ++i) root.push_back({states.data() + i * dim, dim});
  auto leaf = m.make_belief_leaf();
  leaf->prepare(root);
  std::vector<double> s(states.begin(), states.begin() + static_cast<std::ptrdiff_t>(dim));
  s[0] = 5.0;
  s[1] = 1.5;
  const std::vector<int> actions{Passage::kForward, Passage::kScan, Passage::kRight};
  const std::vector<double> obs{0, 0, 0, 2.3, 1.8, 2.4, 0, 0, 0};
  for (auto _ : state) benchmark::DoNotOptimize(leaf->value(s, actions, obs, 4));
  state.counters["leaves/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PassagePathBeliefPrepare(benchmark::State& state) {
  PassageConfig c;
  c.leaf = PassageLeaf::lane_path_belief;
  Passage m(c);
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto dim = static_cast<std::size_t>(m.state_dim());
  const std::vector<double> states = prior_states(m, n, 8);
  ParticleBelief root(m.state_dim());
  for (std::size_t i = 0; i < n; ++i) root.push_back({states.data() + i * dim, dim});
  auto leaf = m.make_belief_leaf();
  for (auto _ : state) leaf->prepare(root);
}

void BM_PassageConstruct(benchmark::State& state) {
  for (auto _ : state) {
    Passage m;
    benchmark::DoNotOptimize(&m);
  }
}

}  // namespace

BENCHMARK(BM_PassageStep);
BENCHMARK(BM_PassageObsLogDensity);
BENCHMARK(BM_PassageObsLogDensityBatch)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PassageLaneHeuristic);
BENCHMARK(BM_PassageLaneRollout);
BENCHMARK(BM_PassageFullyObservedValue);
BENCHMARK(BM_PassagePathBeliefLeaf)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PassagePathBeliefPrepare)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PassageConstruct)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
