// LABECOP episodes/s on LightDark1D through the C ABI: the native scenario
// against the same problem as a host model of C callbacks
// (tests/capi/light_dark_callbacks.c), with and without the Gaussian
// prediction callback, with one payload per instance (no locking) and with a
// shared payload (every callback call serialised by the model's mutex).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

#include "labecop/labecop.h"
#include "light_dark_callbacks.h"

namespace {

enum Kind { kNative = 0, kCallbacksGaussian = 1, kCallbacksNoGaussian = 2 };

void require_ok(int status, const char* what) {
  if (status == LBC_OK) return;
  std::fprintf(stderr, "%s: %s\n", what, lbc_last_error()->message);
  std::abort();
}

lbc_model* make_model(Kind kind, bool clone, light_dark_payload* payload) {
  lbc_model* m = nullptr;
  if (kind == kNative) {
    require_ok(lbc_model_create(&m, "light_dark_1d", nullptr), "lbc_model_create");
    return m;
  }
  lbc_model_callbacks cb;
  require_ok(lbc_model_callbacks_init(&cb, sizeof cb), "lbc_model_callbacks_init");
  light_dark_callbacks(&cb, kind == kCallbacksGaussian ? 1 : 0, clone ? 1 : 0);
  require_ok(lbc_model_create_callbacks(&m, &cb, payload), "lbc_model_create_callbacks");
  return m;
}

// One iteration: a fresh 1000-particle belief (untimed), then one planning
// step of 2000 LABECOP episodes.
void BM_LightDarkPlan(benchmark::State& state) {
  const auto kind = static_cast<Kind>(state.range(0));
  const bool clone = state.range(1) != 0;
  light_dark_payload payload;
  light_dark_payload_init(&payload);
  lbc_model* model = make_model(kind, clone, &payload);
  lbc_planner* planner = nullptr;
  require_ok(lbc_planner_create(&planner, model, "labecop", "c = 20.0", 7), "lbc_planner_create");
  lbc_budget budget;
  lbc_budget_init(&budget, sizeof budget);
  budget.episodes = 2000;
  std::int64_t episodes = 0;
  for (auto _ : state) {
    state.PauseTiming();
    require_ok(lbc_planner_reset(planner, 1000), "lbc_planner_reset");
    state.ResumeTiming();
    int action = -1;
    require_ok(lbc_planner_plan(planner, &budget, &action), "lbc_planner_plan");
    benchmark::DoNotOptimize(action);
    episodes += budget.episodes;
  }
  state.counters["episodes/s"] =
      benchmark::Counter(static_cast<double>(episodes), benchmark::Counter::kIsRate);
  lbc_planner_free(planner);
  lbc_model_free(model);
}

}  // namespace

BENCHMARK(BM_LightDarkPlan)
    ->ArgNames({"model", "clone"})
    ->Args({kNative, 0})
    ->Args({kCallbacksGaussian, 1})
    ->Args({kCallbacksGaussian, 0})
    ->Args({kCallbacksNoGaussian, 1})
    ->Args({kCallbacksNoGaussian, 0})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
