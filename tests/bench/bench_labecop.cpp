// LABECOP episodes/s and ns per re-weighted entry with a store that already
// holds N episodes (1k, 10k, 100k), on LightDark1D, Passage and 4DOF-Factory:
// the library's planner with history merging on and off, and the planner as it
// was before the merging and the vectorised kernels (a bench-only copy in
// legacy/, docs/labecop.md §Cost), so old and new are compared in one run.
//
// Filter with --benchmark_filter, e.g. 'LightDark1D/new' or '/1000/'; the old
// planner at 100k stored takes minutes to fill its store (twice: see run()).
//
// Under `valgrind --tool=callgrind --collect-atstart=no`, only the measured
// episodes are counted (the store is filled outside), so instructions per
// re-weighted entry = Ir / (entries/episode · iterations), whatever the load.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "factory_4dof/factory_4dof.hpp"
#include "labecop/solvers/labecop.hpp"
#include "legacy/legacy_labecop.hpp"
#include "light_dark_1d/light_dark_1d.hpp"
#include "passage/passage.hpp"

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_TOGGLE_COLLECT
#endif

using namespace labecop;

namespace {

struct Scenario {
  std::string name;
  std::unique_ptr<Model> model;
  double c;  // the UCB constant of the scenario's TOML file
};

ParticleBelief initial_belief(const Model& model) {
  Rng rng(1);
  return SirFilter(model, {1000, 10.0}).initial_belief(rng);
}

// Fills the store to `stored` episodes (not measured).
template <class PlannerT>
void fill(PlannerT& planner, const ParticleBelief& belief, const Model& model, std::size_t stored) {
  planner.begin(belief, model.max_steps());
  for (std::size_t i = 0; i < stored; ++i) planner.sample_episode();
}

// Measures `batch` episodes at a time on a store of `stored`, refilled from scratch
// between batches (so the store grows by at most batch/stored while measured). The
// first fill is repeated once, so the planner's reused buffers are warm, as in a run.
template <class PlannerT, class OptionsT>
void run(benchmark::State& state, const Model& model, const OptionsT& options) {
  const auto stored = static_cast<std::size_t>(state.range(0));
  const auto batch = static_cast<std::int64_t>(state.range(1));
  const ParticleBelief belief = initial_belief(model);
  PlannerT planner(model, options, 7);
  fill(planner, belief, model, stored);
  fill(planner, belief, model, stored);
  std::uint64_t entries = 0, before = planner.reweighted_entries();
  std::int64_t episodes = 0;
  CALLGRIND_TOGGLE_COLLECT;
  for (auto _ : state) {
    if (episodes > 0 && episodes % batch == 0) {
      CALLGRIND_TOGGLE_COLLECT;
      state.PauseTiming();
      entries += planner.reweighted_entries() - before;
      fill(planner, belief, model, stored);
      before = planner.reweighted_entries();
      state.ResumeTiming();
      CALLGRIND_TOGGLE_COLLECT;
    }
    planner.sample_episode();
    ++episodes;
  }
  CALLGRIND_TOGGLE_COLLECT;
  entries += planner.reweighted_entries() - before;
  const auto total = static_cast<double>(entries);
  state.counters["episodes/s"] =
      benchmark::Counter(static_cast<double>(episodes), benchmark::Counter::kIsRate);
  // CPU seconds per re-weighted entry (shown with an SI prefix: 2.5n = 2.5 ns).
  state.counters["s/entry"] =
      benchmark::Counter(total, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["entries/episode"] = total / static_cast<double>(episodes);
}

void register_all(const Scenario& s) {
  // {stored, batch, iterations}: batches of at most 10% of the store; at 1k, 20 batches
  // (100 episodes alone are too short to time on a shared machine).
  const std::int64_t sizes[][3] = {{1000, 100, 2000}, {10000, 1000, 1000}, {100000, 2000, 2000}};
  for (const auto& [stored, batch, iterations] : sizes) {
    const Model& m = *s.model;
    const double c = s.c;
    for (const bool merge : {true, false}) {
      benchmark::RegisterBenchmark((s.name + (merge ? "/new_merge" : "/new_nomerge")).c_str(),
                                   [&m, c, merge](benchmark::State& st) {
                                     LabecopOptions o;
                                     o.c = c;
                                     o.merge_histories = merge;
                                     run<LabecopPlanner>(st, m, o);
                                   })
          ->Args({stored, batch})
          ->Iterations(iterations)
          ->Unit(benchmark::kMicrosecond);
    }
    benchmark::RegisterBenchmark((s.name + "/old").c_str(),
                                 [&m, c](benchmark::State& st) {
                                   legacy::LabecopOptions o;
                                   o.c = c;
                                   run<legacy::LabecopPlanner>(st, m, o);
                                 })
        ->Args({stored, batch})
        ->Iterations(iterations)
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  static const Scenario scenarios[] = {{"LightDark1D", std::make_unique<LightDark1D>(), 20.0},
                                       {"Passage", std::make_unique<Passage>(), 1000.0},
                                       {"Factory4Dof", std::make_unique<Factory4Dof>(), 10.0}};
  for (const Scenario& s : scenarios) register_all(s);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
