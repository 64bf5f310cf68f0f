/* A host model in C: a robot on a line looks for the dock at 0. Each step it
   moves one cell left or right and measures its position with Gaussian noise
   (std 1); "dock" ends the run with +10 at 0 and -10 elsewhere. */
#include <math.h>
#include <stdio.h>

#include "labecop/labecop.h"

typedef struct dock { double noise; } dock; /* the payload: the host's own data */

static int initial_state(void* payload, lbc_rng* rng, double* state) {
  int64_t x;
  (void)payload;
  if (lbc_rng_integer(rng, -5, 5, &x) != LBC_OK) return 1;
  state[0] = (double)x;
  return 0;
}

static int step(void* payload, const double* state, int action, lbc_rng* rng,
                double* next_state, double* obs, double* reward, int* terminal) {
  const dock* d = payload;
  double z;
  if (action == 1) { /* dock */
    next_state[0] = state[0];
    obs[0] = 0.0;
    *reward = state[0] == 0.0 ? 10.0 : -10.0;
    *terminal = 1;
    return 0;
  }
  next_state[0] = state[0] + (action == 0 ? -1.0 : 1.0);
  if (lbc_rng_normal(rng, &z) != LBC_OK) return 1;
  obs[0] = next_state[0] + d->noise * z;
  *reward = -1.0;
  return 0;
}

static int obs_log_density(void* payload, const double* next_state, int action,
                           const double* obs, double* log_density) {
  const dock* d = payload;
  const double z = (obs[0] - next_state[0]) / d->noise;
  *log_density = action == 1 ? 0.0 : -0.5 * z * z;
  return 0;
}

int main(void) {
  static const char* const actions[3] = {"left", "dock", "right"};
  dock d = {1.0};
  lbc_model_callbacks cb;
  lbc_model* model = NULL;
  lbc_planner* planner = NULL;
  lbc_rng* world = NULL;
  lbc_budget budget;
  double state, total = 0.0;
  int status = 1;

  lbc_model_callbacks_init(&cb, sizeof cb);
  cb.name = "dock";
  cb.state_dim = 1;
  cb.obs_dim = 1;
  cb.num_actions = 3;
  cb.action_names = actions;
  cb.discount = 0.95;
  cb.max_steps = 30;
  cb.sample_initial_state = initial_state;
  cb.step = step;
  cb.obs_log_density = obs_log_density;
  if (lbc_model_create_callbacks(&model, &cb, &d) != LBC_OK ||
      lbc_planner_create(&planner, model, "pomcpow", NULL, 42) != LBC_OK ||
      lbc_rng_create(&world, lbc_derive_seed(42, 1)) != LBC_OK ||
      lbc_planner_reset(planner, 500) != LBC_OK) {
    fprintf(stderr, "%s\n", lbc_last_error()->message);
    goto done;
  }
  lbc_model_sample_initial_state(model, world, &state, 1);
  lbc_budget_init(&budget, sizeof budget);
  budget.episodes = 500;
  for (int t = 0; t < cb.max_steps; ++t) {
    int action, terminal;
    double next, obs, reward;
    if (lbc_planner_plan(planner, &budget, &action) != LBC_OK ||
        lbc_model_step(model, &state, 1, action, world, &next, 1, &obs, 1, &reward,
                       &terminal) != LBC_OK) {
      fprintf(stderr, "%s\n", lbc_last_error()->message);
      goto done;
    }
    printf("%s at %g: reward %g\n", actions[action], state, reward);
    total += reward;
    if (terminal) break;
    lbc_planner_update(planner, action, &obs, 1);
    state = next;
  }
  printf("total reward %g\n", total);
  status = 0;
done:
  lbc_rng_free(world);
  lbc_planner_free(planner);
  lbc_model_free(model);
  return status;
}
