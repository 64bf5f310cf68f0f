/* An external program built against an installed labecop (by find_package and
   by pkg-config): it plans a few steps of one run at a fixed episode budget
   and prints the actions, which must not depend on how it was built. */
#include <stdio.h>

#include "labecop/labecop.h"

/* The model to plan on; everything else only uses its lbc_model. */
static int make_model(lbc_model** out) {
  return lbc_model_create(out, "light_dark_1d", "max_steps = 20");
}

static int fail(const char* what) {
  const lbc_error* e = lbc_last_error();
  fprintf(stderr, "%s failed: %s: %s\n", what, lbc_status_name(e->code), e->message);
  return 1;
}

int main(void) {
  if (lbc_abi_version() != LBC_ABI_VERSION) {
    fprintf(stderr, "header ABI %d, library ABI %d\n", LBC_ABI_VERSION, lbc_abi_version());
    return 1;
  }
  const uint64_t seed = 3;
  lbc_model* model = NULL;
  lbc_planner* planner = NULL;
  lbc_rng* world = NULL;
  if (make_model(&model) != LBC_OK) return fail("make_model");
  lbc_model_info info;
  lbc_model_info_init(&info, sizeof info);
  if (lbc_model_get_info(model, &info) != LBC_OK) return fail("lbc_model_get_info");
  if (info.state_dim > 16 || info.obs_dim > 16) return fail("dimensions over 16");
  if (lbc_planner_create(&planner, model, "labecop", "c = 20.0", seed) != LBC_OK)
    return fail("lbc_planner_create");
  if (lbc_rng_create(&world, lbc_derive_seed(seed, 1)) != LBC_OK) return fail("lbc_rng_create");
  if (lbc_planner_reset(planner, 500) != LBC_OK) return fail("lbc_planner_reset");

  double state[16], next[16], obs[16], reward = 0.0, total = 0.0;
  const size_t ns = (size_t)info.state_dim, no = (size_t)info.obs_dim;
  int terminal = 0;
  if (lbc_model_sample_initial_state(model, world, state, ns) != LBC_OK) return fail("b0");
  lbc_budget budget;
  lbc_budget_init(&budget, sizeof budget);
  budget.episodes = 200;
  printf("labecop %s actions:", lbc_version_string());
  for (int t = 0; t < 8 && !terminal; ++t) {
    int action = -1;
    if (lbc_planner_plan(planner, &budget, &action) != LBC_OK) return fail("lbc_planner_plan");
    if (lbc_model_step(model, state, ns, action, world, next, ns, obs, no, &reward, &terminal) !=
        LBC_OK)
      return fail("lbc_model_step");
    printf(" %d", action);
    total += reward;
    if (!terminal && lbc_planner_update(planner, action, obs, no) != LBC_OK)
      return fail("lbc_planner_update");
    for (size_t i = 0; i < ns; ++i) state[i] = next[i];
  }
  printf("\nreturn %.6f\n", total);
  lbc_rng_free(world);
  lbc_planner_free(planner);
  lbc_model_free(model);
  return 0;
}
