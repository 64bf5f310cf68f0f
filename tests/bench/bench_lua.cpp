// Lua LightDark1D against the native one: LABECOP episodes/s with a store of
// 1k and 10k episodes, and the cost of single model calls.
//
// Variants of the Lua model: "lua" is lua/examples/light_dark_1d.lua as
// shipped (with predict_gaussian_observation, so LABECOP re-weights from its
// cache); "lua_batch" drops that function (LABECOP calls the script's
// obs_log_density_batch once per depth); "nolimit" runs without the
// instruction-count hook (instruction_limit = 0 and time_limit_ms = 0).
#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>
#include <sstream>

#include "labecop/lua_model.hpp"
#include "labecop/solvers/labecop.hpp"
#include "light_dark_1d/light_dark_1d.hpp"

using namespace labecop;

namespace {

std::string read_script() {
  std::ifstream in(std::string(LABECOP_SOURCE_DIR) + "/lua/examples/light_dark_1d.lua");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

enum Variant { native = 0, lua = 1, lua_batch = 2, lua_nolimit = 3 };

std::unique_ptr<Model> make_model(int variant) {
  if (variant == native) return std::make_unique<LightDark1D>();
  ModelSpec spec;
  spec.script_path = "light_dark_1d.lua";
  spec.script_source = read_script();
  if (variant == lua_batch) {
    const std::string hook = "function model.predict_gaussian_observation";
    spec.script_source.replace(spec.script_source.find(hook), hook.size(),
                               "local function unused_prediction");
  }
  if (variant == lua_nolimit) {
    spec.script_options.set("instruction_limit", std::int64_t{0});
    spec.script_options.set("time_limit_ms", std::int64_t{0});
  }
  return load_lua_model(spec)->create();
}

const char* variant_name(int variant) {
  static const char* names[] = {"native", "lua", "lua_batch", "lua_nolimit"};
  return names[variant];
}

ParticleBelief initial_belief(const Model& model) {
  Rng rng(1);
  return SirFilter(model, {1000, 10.0}).initial_belief(rng);
}

void BM_LabecopEpisodes(benchmark::State& state) {
  const auto model = make_model(static_cast<int>(state.range(0)));
  const auto stored = static_cast<std::size_t>(state.range(1));
  const ParticleBelief belief = initial_belief(*model);
  LabecopPlanner planner(*model, LabecopOptions{20.0}, 7);
  planner.begin(belief, 100);
  for (std::size_t i = 0; i < stored; ++i) planner.sample_episode();
  std::int64_t episodes = 0;
  for (auto _ : state) {
    planner.sample_episode();
    ++episodes;
  }
  state.SetLabel(variant_name(static_cast<int>(state.range(0))));
  state.counters["episodes/s"] =
      benchmark::Counter(static_cast<double>(episodes), benchmark::Counter::kIsRate);
}

void BM_Step(benchmark::State& state) {
  const auto model = make_model(static_cast<int>(state.range(0)));
  Rng rng(3);
  double s = 0, sn = 0, o = 0;
  int a = 0;
  for (auto _ : state) {
    a = a == 0 ? 3 : 0;  // -10 and +1: never terminal
    model->step({&s, 1}, a, rng, {&sn, 1}, {&o, 1});
    s = sn;
    benchmark::DoNotOptimize(o);
  }
  state.SetLabel(variant_name(static_cast<int>(state.range(0))));
  state.SetItemsProcessed(state.iterations());
}

void BM_ObsLogDensity(benchmark::State& state) {
  const auto model = make_model(static_cast<int>(state.range(0)));
  double s = 3, o = 2.5;
  for (auto _ : state) benchmark::DoNotOptimize(model->obs_log_density({&s, 1}, 1, {&o, 1}));
  state.SetLabel(variant_name(static_cast<int>(state.range(0))));
  state.SetItemsProcessed(state.iterations());
}

void BM_ObsLogDensityBatch1000(benchmark::State& state) {
  const auto model = make_model(static_cast<int>(state.range(0)));
  std::vector<double> states(1000), out(1000);
  for (std::size_t i = 0; i < states.size(); ++i) states[i] = static_cast<double>(i % 121) - 60;
  const double o = 2.5;
  for (auto _ : state) {
    model->obs_log_density_batch(states, 1, {&o, 1}, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetLabel(variant_name(static_cast<int>(state.range(0))));
  state.SetItemsProcessed(state.iterations() * 1000);
}

}  // namespace

BENCHMARK(BM_LabecopEpisodes)
    ->ArgsProduct({{native, lua, lua_batch, lua_nolimit}, {1000}})
    ->Iterations(300)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LabecopEpisodes)
    ->ArgsProduct({{native, lua, lua_batch}, {10000}})
    ->Iterations(1000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step)->DenseRange(native, lua_nolimit);
BENCHMARK(BM_ObsLogDensity)->DenseRange(native, lua_nolimit);
BENCHMARK(BM_ObsLogDensityBatch1000)->DenseRange(native, lua_nolimit);

BENCHMARK_MAIN();
