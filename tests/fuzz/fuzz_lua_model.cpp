// Fuzz target: a Lua model script through the C ABI. The input is the script;
// it is loaded by lbc_model_create_script_text under small limits, and when it
// loads, every model call is made once or twice and a planner plans a few
// episodes with it. A script can only make these calls fail with a status:
// never crash the host, leak, or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "labecop/labecop.h"

namespace {

using labecop_fuzz::check_status;
using labecop_fuzz::fetch_text;

// Small enough that a runaway script fails fast; big enough for the shipped examples.
constexpr const char* kLimits = "memory_limit_mb = 16\ninstruction_limit = 200000";
// The shipped examples read these; other scripts ignore them.
constexpr const char* kParams = "max_steps = 5\nleaf = \"rollout\"";
constexpr int kMaxDim = 64;  // larger models load, but are not stepped

struct Handles {
  lbc_model* model = nullptr;
  lbc_rng* rng = nullptr;
  lbc_planner* planner = nullptr;
  ~Handles() {
    lbc_planner_free(planner);
    lbc_rng_free(rng);
    lbc_model_free(model);
  }
};

void call_model(const lbc_model* model, const lbc_model_info& info, lbc_rng* rng) {
  const auto state_dim = static_cast<std::size_t>(info.state_dim);
  const auto obs_dim = static_cast<std::size_t>(info.obs_dim);
  std::vector<double> state(state_dim), next(state_dim), obs(obs_dim);
  fetch_text([&](char* buf, std::size_t capacity, std::size_t* needed) {
    return check_status(lbc_model_name(model, buf, capacity, needed), "lbc_model_name");
  });
  for (int action = 0; action < info.num_actions && action < 4; ++action)
    fetch_text([&](char* buf, std::size_t capacity, std::size_t* needed) {
      return check_status(lbc_model_action_name(model, action, buf, capacity, needed),
                          "lbc_model_action_name");
    });
  if (check_status(lbc_model_sample_initial_state(model, rng, state.data(), state_dim),
                   "lbc_model_sample_initial_state") != LBC_OK)
    return;
  for (int action = 0; action < info.num_actions && action < 4; ++action) {
    double reward = 0;
    int terminal = 0;
    if (check_status(lbc_model_step(model, state.data(), state_dim, action, rng, next.data(),
                                    state_dim, obs.data(), obs_dim, &reward, &terminal),
                     "lbc_model_step") != LBC_OK)
      continue;
    double log_density = 0;
    check_status(lbc_model_obs_log_density(model, next.data(), state_dim, action, obs.data(),
                                           obs_dim, &log_density),
                 "lbc_model_obs_log_density");
    check_status(lbc_model_is_terminal(model, next.data(), state_dim, &terminal),
                 "lbc_model_is_terminal");
  }
}

// POMCPOW calls the most script functions per episode (step, density, heuristic or rollout).
void plan_a_little(Handles& h, const lbc_model_info& info) {
  if (check_status(lbc_planner_create(&h.planner, h.model, "pomcpow", nullptr, 7),
                   "lbc_planner_create") != LBC_OK)
    return;
  if (check_status(lbc_planner_reset(h.planner, 16), "lbc_planner_reset") != LBC_OK) return;
  lbc_budget budget;
  lbc_budget_init(&budget, sizeof budget);
  budget.episodes = 8;
  int action = 0;
  if (check_status(lbc_planner_plan(h.planner, &budget, &action), "lbc_planner_plan") != LBC_OK)
    return;
  std::vector<double> obs(static_cast<std::size_t>(info.obs_dim), 0.0);
  check_status(lbc_planner_update(h.planner, action, obs.data(), obs.size()), "lbc_planner_update");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (std::memchr(data, 0, size) != nullptr) return -1;  // the ABI takes NUL-terminated text
  const std::string script(reinterpret_cast<const char*>(data), size);
  Handles h;
  if (check_status(
          lbc_model_create_script_text(&h.model, script.c_str(), "fuzz.lua", kParams, kLimits),
          "lbc_model_create_script_text") != LBC_OK)
    return 0;
  lbc_model_info info;
  lbc_model_info_init(&info, sizeof info);
  check_status(lbc_model_get_info(h.model, &info), "lbc_model_get_info");
  if (info.state_dim > kMaxDim || info.obs_dim > kMaxDim) return 0;
  if (check_status(lbc_rng_create(&h.rng, 42), "lbc_rng_create") != LBC_OK) return 0;
  call_model(h.model, info, h.rng);
  plan_a_little(h, info);
  return 0;
}
