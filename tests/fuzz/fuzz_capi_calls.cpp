// Fuzz target: sequences of C ABI calls chosen by the input bytes. Two model
// slots, two planner slots and a generator are created, used, reset, fed
// beliefs and observations, and freed in whatever order the bytes say,
// including misuse: freed or missing handles, uninitialised structs, wrong
// lengths, out-of-range actions, NaN and infinite numbers. Within the
// header's contract (buffers as long as the lengths passed), every call must
// return a status other than LBC_EINTERNAL, with a message when it fails.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "labecop/labecop.h"

namespace {

using labecop_fuzz::ByteReader;
using labecop_fuzz::check_status;

constexpr int kMaxCalls = 48;  // bounds the work of one input
constexpr std::size_t kMaxParticles = 64;

struct ModelSlot {
  lbc_model* model = nullptr;
  lbc_model_info info{};
};

struct PlannerSlot {
  lbc_planner* planner = nullptr;
  lbc_model_info info{};  // of the model it was made from
};

class CallSequence {
 public:
  explicit CallSequence(ByteReader& in) : in_(in) {}
  ~CallSequence() {
    for (PlannerSlot& p : planners_) lbc_planner_free(p.planner);
    for (ModelSlot& m : models_) lbc_model_free(m.model);
    lbc_rng_free(rng_);
  }
  CallSequence(const CallSequence&) = delete;
  CallSequence& operator=(const CallSequence&) = delete;

  void run() {
    for (int i = 0; i < kMaxCalls && !in_.empty(); ++i) call(in_.pick(13));
  }

 private:
  void call(std::size_t which) {
    switch (which) {
      case 0:
        create_model();
        break;
      case 1:
        free_model();
        break;
      case 2:
        create_planner();
        break;
      case 3:
        free_planner();
        break;
      case 4:
        reset();
        break;
      case 5:
        set_belief();
        break;
      case 6:
        plan();
        break;
      case 7:
        update();
        break;
      case 8:
        stats();
        break;
      case 9:
        belief();
        break;
      case 10:
        model_calls();
        break;
      case 11:
        rng_calls();
        break;
      default:
        names();
        break;
    }
  }

  ModelSlot& model_slot() { return models_[in_.pick(models_.size())]; }
  PlannerSlot& planner_slot() { return planners_[in_.pick(planners_.size())]; }

  // A length: mostly the right one, sometimes one off or zero.
  std::size_t length(int right) {
    const auto n = static_cast<std::size_t>(right);
    switch (in_.pick(8)) {
      case 0:
        return n + 1;
      case 1:
        return n > 0 ? n - 1 : 0;
      default:
        return n;
    }
  }

  std::vector<double> numbers(std::size_t n) {
    std::vector<double> v(n);
    for (double& x : v) x = in_.number();
    return v;
  }

  int action(const lbc_model_info& info) {
    const std::uint8_t b = in_.byte();
    if (b >= 0xf8) return static_cast<int>(b) - 0x100;             // negative
    return info.num_actions > 0 ? b % (info.num_actions + 1) : b;  // one past the end at times
  }

  void create_model() {
    // Not factory_4dof: building its ODE world takes about a second in this build, which
    // would make it most of the fuzzing time; the experiment-file target covers its loading.
    static constexpr std::array<const char*, 7> scenarios = {
        "light_dark_1d", "tiger", "tag", "rock_sample", "passage", "no_such", nullptr};
    static constexpr std::array<const char*, 6> params = {
        nullptr, "", "max_steps = 5", "discount = 2.0", "light = [", "unknown = 1"};
    ModelSlot& slot = model_slot();
    lbc_model_free(slot.model);
    slot = ModelSlot{};
    const std::size_t which = in_.pick(scenarios.size() + 1);
    const char* toml = params[in_.pick(params.size())];
    const int status = which == scenarios.size()
                           ? lbc_model_create_script(
                                 &slot.model, LABECOP_FUZZ_SCRIPT_DIR "/light_dark_1d.lua", toml)
                           : lbc_model_create(&slot.model, scenarios[which], toml);
    if (check_status(status, "lbc_model_create") != LBC_OK) return;
    lbc_model_info_init(&slot.info, sizeof slot.info);
    check_status(lbc_model_get_info(slot.model, &slot.info), "lbc_model_get_info");
  }

  void free_model() {
    ModelSlot& slot = model_slot();
    lbc_model_free(slot.model);  // planners made from it stay valid
    slot = ModelSlot{};
  }

  void create_planner() {
    static constexpr std::array<const char*, 7> solvers = {"labecop", "pomcpow", "pomcp", "abt",
                                                           "despot",  "nope",    nullptr};
    static constexpr std::array<const char*, 5> params = {nullptr, "c = 10.0", "max_depth = 3",
                                                          "c = -1", "reuse_tree = false"};
    PlannerSlot& slot = planner_slot();
    const ModelSlot& from = model_slot();
    lbc_planner_free(slot.planner);
    slot = PlannerSlot{};
    const char* solver = solvers[in_.pick(solvers.size())];
    const char* toml = params[in_.pick(params.size())];
    // DESPOT's defaults (500 scenarios, depth 90) are far too much work for one input.
    if (solver && std::string(solver) == "despot" && in_.pick(4) != 0)
      toml = "num_scenarios = 4\nsearch_depth = 5\nmax_policy_sim_len = 5";
    const int status = lbc_planner_create(&slot.planner, from.model, solver, toml, in_.u64());
    if (check_status(status, "lbc_planner_create") == LBC_OK) slot.info = from.info;
  }

  void free_planner() {
    PlannerSlot& slot = planner_slot();
    lbc_planner_free(slot.planner);
    slot = PlannerSlot{};
  }

  void reset() {
    PlannerSlot& slot = planner_slot();
    const std::size_t n = in_.pick(kMaxParticles + 1);  // 0 is refused
    check_status(lbc_planner_reset(slot.planner, n), "lbc_planner_reset");
  }

  void set_belief() {
    PlannerSlot& slot = planner_slot();
    const std::size_t n = in_.pick(9);
    const std::vector<double> states = numbers(n * static_cast<std::size_t>(slot.info.state_dim));
    const bool weighted = in_.pick(2) == 0;
    const std::vector<double> weights = numbers(weighted ? n : 0);
    check_status(
        lbc_planner_set_belief(slot.planner, states.data(), n, weighted ? weights.data() : nullptr),
        "lbc_planner_set_belief");
  }

  void plan() {
    PlannerSlot& slot = planner_slot();
    lbc_budget budget{};
    if (in_.pick(8) != 0) lbc_budget_init(&budget, sizeof budget);  // else struct_size 0
    budget.episodes = 1 + static_cast<std::int64_t>(in_.pick(16));
    switch (in_.pick(4)) {
      case 0:
        budget.time_s = in_.any_double();
        break;  // the episode cap still ends it
      case 1:
        budget.episodes = 0;
        budget.time_s = 0.001;
        break;
      case 2:
        budget.episodes = 0;
        break;  // no limit: refused
      default:
        break;
    }
    budget.steps_left = static_cast<int>(in_.pick(8));
    int action = -1;
    check_status(lbc_planner_plan(slot.planner, &budget, &action), "lbc_planner_plan");
  }

  void update() {
    PlannerSlot& slot = planner_slot();
    const int a = action(slot.info);
    const std::size_t obs_len = length(slot.info.obs_dim);
    const std::vector<double> obs = numbers(obs_len);
    check_status(lbc_planner_update(slot.planner, a, obs.data(), obs_len), "lbc_planner_update");
  }

  void stats() {
    const PlannerSlot& slot = planner_slot();
    lbc_plan_stats stats{};
    if (in_.pick(8) != 0) lbc_plan_stats_init(&stats, sizeof stats);
    const std::size_t capacity = in_.pick(6);
    std::vector<double> q(capacity), weight(capacity);
    const bool arrays = in_.pick(2) == 0;
    const int status = lbc_planner_get_stats(slot.planner, &stats, arrays ? q.data() : nullptr,
                                             arrays ? weight.data() : nullptr, capacity);
    check_status(status, "lbc_planner_get_stats");
  }

  void belief() {
    const PlannerSlot& slot = planner_slot();
    lbc_belief_info info{};
    if (in_.pick(8) != 0) lbc_belief_info_init(&info, sizeof info);
    check_status(lbc_planner_belief_info(slot.planner, &info), "lbc_planner_belief_info");
    const std::size_t states_capacity = in_.pick(2 * kMaxParticles);
    const std::size_t weights_capacity = in_.pick(kMaxParticles + 1);
    std::vector<double> states(states_capacity), weights(weights_capacity);
    std::size_t n = 0;
    check_status(lbc_planner_belief_particles(slot.planner, states.data(), states_capacity,
                                              weights.data(), weights_capacity, &n),
                 "lbc_planner_belief_particles");
  }

  void model_calls() {
    const ModelSlot& slot = model_slot();
    const std::size_t state_len = length(slot.info.state_dim);
    const std::size_t obs_len = length(slot.info.obs_dim);
    std::vector<double> state = numbers(state_len);
    std::vector<double> next(state_len), obs = numbers(obs_len);
    const int a = action(slot.info);
    double reward = 0, log_density = 0;
    int terminal = 0;
    switch (in_.pick(4)) {
      case 0:
        check_status(lbc_model_sample_initial_state(slot.model, rng_, state.data(), state_len),
                     "lbc_model_sample_initial_state");
        break;
      case 1:
        check_status(lbc_model_step(slot.model, state.data(), state_len, a, rng_, next.data(),
                                    state_len, obs.data(), obs_len, &reward, &terminal),
                     "lbc_model_step");
        break;
      case 2:
        check_status(lbc_model_obs_log_density(slot.model, state.data(), state_len, a, obs.data(),
                                               obs_len, &log_density),
                     "lbc_model_obs_log_density");
        break;
      default:
        check_status(lbc_model_is_terminal(slot.model, state.data(), state_len, &terminal),
                     "lbc_model_is_terminal");
    }
  }

  void rng_calls() {
    double u = 0;
    switch (in_.pick(4)) {
      case 0:
        lbc_rng_free(rng_);
        rng_ = nullptr;
        check_status(lbc_rng_create(&rng_, in_.u64()), "lbc_rng_create");
        break;
      case 1:
        check_status(lbc_rng_reseed(rng_, in_.u64()), "lbc_rng_reseed");
        break;
      case 2:
        check_status(lbc_rng_uniform(rng_, &u), "lbc_rng_uniform");
        break;
      default:
        lbc_rng_free(rng_);
        rng_ = nullptr;
    }
  }

  // Text into buffers of every size: too small (LBC_EBUFSIZE), exact, NULL.
  void names() {
    const ModelSlot& slot = model_slot();
    const std::size_t capacity = in_.pick(24);
    std::vector<char> buf(capacity);
    char* out = capacity > 0 ? buf.data() : nullptr;
    std::size_t needed = 0;
    lbc_model_info info{};
    switch (in_.pick(4)) {
      case 0:
        check_status(lbc_model_name(slot.model, out, capacity, &needed), "lbc_model_name");
        break;
      case 1:
        check_status(lbc_model_action_name(slot.model, action(slot.info), out, capacity, &needed),
                     "lbc_model_action_name");
        break;
      case 2:
        if (in_.pick(4) != 0) lbc_model_info_init(&info, sizeof info);
        check_status(lbc_model_get_info(slot.model, &info), "lbc_model_get_info");
        break;
      default:
        check_status(lbc_registry_json(out, capacity, &needed), "lbc_registry_json");
    }
  }

  ByteReader& in_;
  std::array<ModelSlot, 2> models_{};
  std::array<PlannerSlot, 2> planners_{};
  lbc_rng* rng_ = nullptr;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  CallSequence(in).run();
  return 0;
}
