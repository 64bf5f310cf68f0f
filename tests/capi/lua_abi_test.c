/* Lua models through the C ABI: from a script path and from script text, the
   same episodes as the native LightDark1D under the labecop solver, and bad or
   runaway scripts as error statuses with file and line (the host carries on). */
#include <labecop/labecop.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

#define CHECK_STATUS(call, want)                                                              \
  do {                                                                                        \
    const int status_ = (call);                                                               \
    if (status_ != (want)) {                                                                  \
      fprintf(stderr, "%s:%d: %s returned %s (%s), expected %s\n", __FILE__, __LINE__, #call, \
              lbc_status_name(status_), lbc_last_error()->message, lbc_status_name(want));    \
      ++failures;                                                                             \
    }                                                                                         \
  } while (0)

#define CHECK_OK(call) CHECK_STATUS(call, LBC_OK)

static const char* kScript =
    "local M = { state_dim = 1, obs_dim = 1, actions = { 'stay', 'loop' }, discount = 0.9,\n"
    "            max_steps = 5 }\n"
    "function M.initial_state(rng) return params.start or 0 end\n"
    "function M.step(s, a, rng)\n"
    "  if a == 2 then while true do end end\n"
    "  return s[1] + 1, rng:normal(s[1] + 1, 1), -1, false\n"
    "end\n"
    "function M.obs_log_density(s, a, o) return -0.5 * (o[1] - s[1])^2 end\n"
    "return M\n";

static void test_script_text(void) {
  lbc_model* m = NULL;
  CHECK_OK(lbc_model_create_script_text(&m, kScript, "inline.lua", "start = 3",
                                        "instruction_limit = 100000"));
  CHECK(m != NULL);
  if (!m) return;
  lbc_model_info info;
  CHECK_OK(lbc_model_info_init(&info, sizeof info));
  CHECK_OK(lbc_model_get_info(m, &info));
  CHECK(info.state_dim == 1 && info.obs_dim == 1 && info.num_actions == 2);
  CHECK(info.discount == 0.9 && info.max_steps == 5 && info.has_heuristic == 0);
  char name[32];
  CHECK_OK(lbc_model_name(m, name, sizeof name, NULL));
  CHECK(strcmp(name, "inline") == 0);
  CHECK_OK(lbc_model_action_name(m, 1, name, sizeof name, NULL));
  CHECK(strcmp(name, "loop") == 0);

  lbc_rng* rng = NULL;
  CHECK_OK(lbc_rng_create(&rng, 9));
  double s = 0, sn = 0, o = 0, r = 0;
  int terminal = 1;
  CHECK_OK(lbc_model_sample_initial_state(m, rng, &s, 1));
  CHECK(s == 3.0); /* params reached the script */
  CHECK_OK(lbc_model_step(m, &s, 1, 0, rng, &sn, 1, &o, 1, &r, &terminal));
  CHECK(sn == 4.0 && r == -1.0 && terminal == 0);

  /* A runaway step is stopped by the instruction limit: an error status with
     the script's file and line, and the model still works afterwards. */
  CHECK_STATUS(lbc_model_step(m, &s, 1, 1, rng, &sn, 1, &o, 1, &r, &terminal), LBC_ESCRIPT);
  CHECK(strstr(lbc_last_error()->message, "instruction limit of 100000 exceeded") != NULL);
  CHECK(strstr(lbc_last_error()->message, "model function 'step'") != NULL);
  CHECK(lbc_last_error()->file != NULL && strcmp(lbc_last_error()->file, "inline.lua") == 0);
  CHECK(lbc_last_error()->line == 5);
  CHECK_OK(lbc_model_step(m, &s, 1, 0, rng, &sn, 1, &o, 1, &r, &terminal));

  /* A planner made from a script model plans with its own Lua state. */
  lbc_planner* p = NULL;
  CHECK_OK(lbc_planner_create(&p, m, "labecop", "c = 5.0", 4));
  if (p) {
    lbc_budget budget;
    CHECK_OK(lbc_budget_init(&budget, sizeof budget));
    budget.episodes = 20;
    CHECK_OK(lbc_planner_reset(p, 50));
    int action = -1;
    /* Some episodes take the endless action: planning fails cleanly. */
    const int st = lbc_planner_plan(p, &budget, &action);
    CHECK(st == LBC_OK || st == LBC_ESCRIPT);
    lbc_planner_free(p);
  }
  lbc_rng_free(rng);
  lbc_model_free(m);
}

static void test_bad_scripts(void) {
  lbc_model* m = NULL;
  CHECK_STATUS(lbc_model_create_script_text(&m, "local x = = 1\n", "syntax.lua", NULL, NULL),
               LBC_ESCRIPT);
  CHECK(lbc_last_error()->line == 1);
  CHECK(strstr(lbc_last_error()->message, "syntax.lua:1:") != NULL);
  CHECK(m == NULL);

  CHECK_STATUS(lbc_model_create_script_text(&m, "\n\nlocal f = io.open('/etc/passwd')\n",
                                            "escape.lua", NULL, NULL),
               LBC_ESCRIPT);
  CHECK(lbc_last_error()->line == 3);
  CHECK(strstr(lbc_last_error()->message, "'io.open' is not available") != NULL);

  CHECK_STATUS(
      lbc_model_create_script_text(&m, "return { state_dim = 1 }", "table.lua", NULL, NULL),
      LBC_ESCRIPT);
  CHECK(strstr(lbc_last_error()->message, "the model table needs 'obs_dim'") != NULL);

  CHECK_STATUS(lbc_model_create_script_text(&m, "local t = {} for i = 1, 1e9 do t[i] = {} end",
                                            "bomb.lua", NULL, "memory_limit_mb = 8"),
               LBC_ESCRIPT);
  CHECK(strstr(lbc_last_error()->message, "memory limit of 8 MB exceeded") != NULL);

  CHECK_STATUS(lbc_model_create_script_text(&m, kScript, "x.lua", NULL, "memory_limit_mb = 0"),
               LBC_ECONFIG);
  CHECK_STATUS(lbc_model_create_script_text(&m, kScript, "x.lua", NULL, "memory = 5"), LBC_ECONFIG);
  CHECK_STATUS(lbc_model_create_script_text(&m, NULL, "x.lua", NULL, NULL), LBC_EINVAL);
  CHECK_STATUS(lbc_model_create_script_text(NULL, kScript, "x.lua", NULL, NULL), LBC_EINVAL);
  CHECK(m == NULL);
}

/* The shipped Lua LightDark1D and the native one plan and act identically. */
static void test_identity_with_native(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/lua/examples/light_dark_1d.lua", LABECOP_SOURCE_DIR);
  lbc_model* lua = NULL;
  lbc_model* native = NULL;
  CHECK_OK(lbc_model_create_script(&lua, path, "light = 10.0"));
  CHECK_OK(lbc_model_create(&native, "light_dark_1d", NULL));
  if (!lua || !native) return;
  lbc_planner* planners[2] = {NULL, NULL};
  lbc_model* models[2] = {native, lua};
  lbc_rng* worlds[2] = {NULL, NULL};
  double state[2], total[2] = {0, 0};
  int steps[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    CHECK_OK(lbc_planner_create(&planners[k], models[k], "labecop", "c = 20.0", 77));
    CHECK_OK(lbc_rng_create(&worlds[k], 1234));
    CHECK_OK(lbc_planner_reset(planners[k], 300));
    CHECK_OK(lbc_model_sample_initial_state(models[k], worlds[k], &state[k], 1));
  }
  if (!planners[0] || !planners[1]) return;
  CHECK(state[0] == state[1]);
  lbc_budget budget;
  CHECK_OK(lbc_budget_init(&budget, sizeof budget));
  budget.episodes = 300;
  for (int t = 0; t < 40; ++t) {
    int action[2], terminal[2];
    double next[2], obs[2], reward[2];
    for (int k = 0; k < 2; ++k) {
      CHECK_OK(lbc_planner_plan(planners[k], &budget, &action[k]));
      CHECK_OK(lbc_model_step(models[k], &state[k], 1, action[k], worlds[k], &next[k], 1, &obs[k],
                              1, &reward[k], &terminal[k]));
      total[k] += reward[k];
      ++steps[k];
      if (!terminal[k]) CHECK_OK(lbc_planner_update(planners[k], action[k], &obs[k], 1));
      state[k] = next[k];
    }
    CHECK(action[0] == action[1]);
    CHECK(obs[0] == obs[1]);
    CHECK(reward[0] == reward[1]);
    if (action[0] != action[1] || terminal[0]) break;
  }
  CHECK(total[0] == total[1] && steps[0] == steps[1] && steps[0] > 0);
  printf("native and Lua: %d steps, total reward %g and %g\n", steps[0], total[0], total[1]);
  for (int k = 0; k < 2; ++k) {
    lbc_planner_free(planners[k]);
    lbc_rng_free(worlds[k]);
  }
  lbc_model_free(lua);
  lbc_model_free(native);
}

/* The particles of the planner's belief, sorted: 1..n when the planner's model
   instance is fresh (counting_global.lua's initial state is its call count). */
static int compare_doubles(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static void check_fresh_belief(const lbc_planner* p, size_t n) {
  double states[8];
  size_t got = 0;
  CHECK_OK(lbc_planner_belief_particles(p, states, 8, NULL, 0, &got));
  CHECK(got == n);
  qsort(states, got, sizeof states[0], compare_doubles);
  for (size_t i = 0; i < got && i < 8; ++i) {
    if (states[i] != (double)(i + 1))
      fprintf(stderr, "particle %zu is %g, expected %zu\n", i, states[i], i + 1);
    CHECK(states[i] == (double)(i + 1));
  }
}

/* The root estimates after planning once with 30 episodes from the current belief. */
static void plan_root_q(lbc_planner* p, double* root_q) {
  lbc_budget budget;
  CHECK_OK(lbc_budget_init(&budget, sizeof budget));
  budget.episodes = 30;
  int action = -1;
  CHECK_OK(lbc_planner_plan(p, &budget, &action));
  lbc_plan_stats stats;
  CHECK_OK(lbc_plan_stats_init(&stats, sizeof stats));
  CHECK_OK(lbc_planner_get_stats(p, &stats, root_q, NULL, 2));
}

/* lbc_planner_reset starts each run on a fresh model instance for the planner,
   as the experiment runner does: what a script counts in a global during one
   run does not reach the next, nor the lbc_model's own instance. */
static void test_reset_isolates_runs(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/tests/lua/scripts/counting_global.lua", LABECOP_SOURCE_DIR);
  lbc_model* m = NULL;
  CHECK_OK(lbc_model_create_script(&m, path, NULL));
  if (!m) return;
  lbc_planner* used = NULL;
  lbc_planner* idle = NULL;
  CHECK_OK(lbc_planner_create(&used, m, "pomcpow", NULL, 21));
  CHECK_OK(lbc_planner_create(&idle, m, "pomcpow", NULL, 21));
  if (!used || !idle) return;
  double q_used[2], q_idle[2];
  CHECK_OK(lbc_planner_reset(used, 6));
  check_fresh_belief(used, 6);
  plan_root_q(used, q_used); /* many counted calls in the planner's instance */
  const double obs = 2.0;
  CHECK_OK(lbc_planner_update(used, 0, &obs, 1));
  CHECK_OK(lbc_planner_reset(used, 6));
  check_fresh_belief(used, 6);

  /* A planner reset twice without running in between plans its second run the
     same: the first run left nothing behind. */
  CHECK_OK(lbc_planner_reset(idle, 6));
  CHECK_OK(lbc_planner_reset(idle, 6));
  plan_root_q(used, q_used);
  plan_root_q(idle, q_idle);
  CHECK(q_used[0] == q_idle[0] && q_used[1] == q_idle[1]);

  lbc_rng* rng = NULL;
  CHECK_OK(lbc_rng_create(&rng, 1));
  double s = 0.0;
  CHECK_OK(lbc_model_sample_initial_state(m, rng, &s, 1));
  CHECK(s == 1.0); /* the model handle's instance is its own */
  lbc_rng_free(rng);
  lbc_planner_free(used);
  lbc_planner_free(idle);
  lbc_model_free(m);
}

int main(void) {
  test_script_text();
  test_bad_scripts();
  test_identity_with_native();
  test_reset_isolates_runs();
  if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
  return failures ? EXIT_FAILURE : EXIT_SUCCESS;
}
