// What a fresh model instance costs: the experiment runner makes two per run
// (world and planner) and lbc_planner_reset one per run, so a run pays twice
// this on top of its planning (docs/lua-models.md, "Instances").
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "labecop/lua_model.hpp"
#include "labecop/registry.hpp"
#include "labecop/scenarios.hpp"

using namespace labecop;

namespace {

std::shared_ptr<const ModelFactory> factory_of(const ModelSpec& spec) {
  static const Registry registry = [] {
    Registry r;
    register_native_scenarios(r);
    r.set_script_loader(lua_script_loader());
    return r;
  }();
  return registry.make_model(spec);
}

void create_instances(benchmark::State& state, const ModelSpec& spec) {
  const auto factory = factory_of(spec);
  for (auto _ : state) {
    std::unique_ptr<Model> model = factory->create();
    benchmark::DoNotOptimize(model.get());
  }
}

void BM_CreateNative(benchmark::State& state, const char* scenario) {
  ModelSpec spec;
  spec.scenario = scenario;
  create_instances(state, spec);
}
BENCHMARK_CAPTURE(BM_CreateNative, factory_4dof, "factory_4dof")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CreateNative, light_dark_1d, "light_dark_1d")->Unit(benchmark::kMicrosecond);

void BM_CreateLua(benchmark::State& state, const char* script) {
  ModelSpec spec;
  spec.script_path = std::string(LABECOP_SOURCE_DIR) + "/lua/examples/" + script;
  create_instances(state, spec);
}
BENCHMARK_CAPTURE(BM_CreateLua, light_dark_1d, "light_dark_1d.lua")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CreateLua, light_dark_2d, "light_dark_2d.lua")->Unit(benchmark::kMicrosecond);

}  // namespace
BENCHMARK_MAIN();
