// The size of LABECOP's store with episode reuse, step by step, with and without the cap
// (docs/solvers.md §LABECOP.8 step 8): per run, the peak over steps of the episodes and of
// the classes (what the memory and the re-weighting scale with) at the end of plan(), for
// the same runs (seeds) under each max_reused_episodes. A study tool, not a test.
//
//   labecop_reuse_store_probe EPISODES RUNS CAP [CAP ...]    (CAP 0: no cap, -1: default)
//
// LightDark1D as scenarios/light_dark_1d.toml (fo_value leaf, c = 20, 1000 particles).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "labecop/registry.hpp"
#include "labecop/scenarios.hpp"
#include "labecop/simulator.hpp"
#include "labecop/solvers/labecop.hpp"

using namespace labecop;

namespace {

// Forwards to the planner and records the store after every plan().
class Recorder final : public Planner {
 public:
  explicit Recorder(LabecopPlanner& p) : p_(p) {}
  int plan(const ParticleBelief& b, const Budget& budget, int steps_left) override {
    const int a = p_.plan(b, budget, steps_left);
    peak_episodes = std::max(peak_episodes, p_.num_episodes());
    peak_classes = std::max(peak_classes, p_.num_classes());
    return a;
  }
  void update(int action, std::span<const double> o, const ParticleBelief& b) override {
    p_.update(action, o, b);
  }
  void reset() override { p_.reset(); }
  const PlanStats& last_stats() const override { return p_.last_stats(); }
  std::size_t peak_episodes = 0, peak_classes = 0;

 private:
  LabecopPlanner& p_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: labecop_reuse_store_probe EPISODES RUNS CAP [CAP ...]\n");
    return 2;
  }
  const long long episodes = std::atoll(argv[1]);
  const int runs = std::atoi(argv[2]);
  Registry registry;
  register_native_scenarios(registry);
  ModelSpec spec;
  spec.scenario = "light_dark_1d";
  spec.params.set("leaf", std::string("fo_value"));
  const auto model = registry.make_model(spec)->create();
  SimOptions sim;
  sim.budget = {0.0, episodes};
  sim.particles = 1000;
  for (int i = 3; i < argc; ++i) {
    LabecopOptions o;
    o.c = 20.0;
    o.reuse_episodes = true;
    o.max_reused_episodes = std::atoll(argv[i]);
    o.merge_histories = std::getenv("NOMERGE") == nullptr;
    double ret = 0.0, ep = 0.0, cl = 0.0, top_ep = 0.0, top_cl = 0.0, fresh = 0.0;
    const std::clock_t start = std::clock();
    for (int r = 0; r < runs; ++r) {
      LabecopPlanner p(*model, o, derive_seed(1, static_cast<std::uint64_t>(r)));
      Recorder rec(p);
      const RunResult run =
          simulate_run(*model, rec, sim, derive_seed(2, static_cast<std::uint64_t>(r)));
      ret += run.discounted_return;
      fresh += static_cast<double>(run.steps) * static_cast<double>(episodes);
      ep += static_cast<double>(rec.peak_episodes);
      cl += static_cast<double>(rec.peak_classes);
      top_ep = std::max(top_ep, static_cast<double>(rec.peak_episodes));
      top_cl = std::max(top_cl, static_cast<double>(rec.peak_classes));
    }
    // CPU time of the whole runs (filter and model included): give the caps interleaved,
    // e.g. "0 -1 0 -1", to see what the load does.
    const double cpu = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
    std::printf(
        "cap %5s: mean return %.2f; per-run peak store: episodes %.0f (max %.0f), classes %.0f "
        "(max %.0f); %.0f fresh episodes per CPU second\n",
        argv[i], ret / runs, ep / runs, top_ep, cl / runs, top_cl, fresh / cpu);
  }
  return 0;
}
