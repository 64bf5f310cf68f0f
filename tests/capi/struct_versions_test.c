/* Struct versions (docs/c-api.md, "Struct versions"): a struct from the first
   header (frozen_v1.h) is accepted and only its own bytes are touched; a size
   newer than the library's struct, or smaller than the first version, is
   refused with a message that says which, and nothing is written. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "frozen_v1.h"

/* Version 1's fields keep their places in today's header (fields only grow at the end). */
#define SAME_PLACE(T, field) \
  _Static_assert(offsetof(T##_v1, field) == offsetof(T, field), #T "." #field " moved")
#define NOT_SMALLER(T) _Static_assert(sizeof(T##_v1) <= sizeof(T), #T " shrank")

SAME_PLACE(lbc_model_info, state_dim);
SAME_PLACE(lbc_model_info, obs_dim);
SAME_PLACE(lbc_model_info, num_actions);
SAME_PLACE(lbc_model_info, discount);
SAME_PLACE(lbc_model_info, max_steps);
SAME_PLACE(lbc_model_info, has_heuristic);
NOT_SMALLER(lbc_model_info);
SAME_PLACE(lbc_budget, time_s);
SAME_PLACE(lbc_budget, episodes);
SAME_PLACE(lbc_budget, steps_left);
NOT_SMALLER(lbc_budget);
SAME_PLACE(lbc_plan_stats, action);
SAME_PLACE(lbc_plan_stats, episodes);
SAME_PLACE(lbc_plan_stats, terminal_samples);
SAME_PLACE(lbc_plan_stats, plan_time_s);
SAME_PLACE(lbc_plan_stats, max_depth_reached);
SAME_PLACE(lbc_plan_stats, fallback_action);
SAME_PLACE(lbc_plan_stats, num_actions);
NOT_SMALLER(lbc_plan_stats);
/* Version 2 appended reused_episodes after every version-1 byte. */
_Static_assert(offsetof(lbc_plan_stats, reused_episodes) >= sizeof(lbc_plan_stats_v1),
               "lbc_plan_stats.reused_episodes overlaps version 1");
SAME_PLACE(lbc_belief_info, particles);
SAME_PLACE(lbc_belief_info, state_dim);
SAME_PLACE(lbc_belief_info, ess);
SAME_PLACE(lbc_belief_info, depleted);
SAME_PLACE(lbc_belief_info, observation_ignored);
NOT_SMALLER(lbc_belief_info);
SAME_PLACE(lbc_progress, done);
SAME_PLACE(lbc_progress, total);
SAME_PLACE(lbc_progress, failed);
SAME_PLACE(lbc_progress, elapsed_s);
SAME_PLACE(lbc_progress, eta_s);
SAME_PLACE(lbc_progress, solver);
SAME_PLACE(lbc_progress, point);
SAME_PLACE(lbc_progress, running_mean);
SAME_PLACE(lbc_progress, solver_runs);
NOT_SMALLER(lbc_progress);
SAME_PLACE(lbc_run_stats, new_runs);
SAME_PLACE(lbc_run_stats, resumed_runs);
SAME_PLACE(lbc_run_stats, failed_runs);
SAME_PLACE(lbc_run_stats, cancelled);
SAME_PLACE(lbc_run_stats, threads);
NOT_SMALLER(lbc_run_stats);
SAME_PLACE(lbc_result_row, solver);
SAME_PLACE(lbc_result_row, solver_name);
SAME_PLACE(lbc_result_row, point);
SAME_PLACE(lbc_result_row, runs);
SAME_PLACE(lbc_result_row, failed);
SAME_PLACE(lbc_result_row, mean);
SAME_PLACE(lbc_result_row, ci95);
SAME_PLACE(lbc_result_row, std);
SAME_PLACE(lbc_result_row, mean_undiscounted);
SAME_PLACE(lbc_result_row, mean_steps);
SAME_PLACE(lbc_result_row, mean_episodes_per_step);
SAME_PLACE(lbc_result_row, median_episodes_per_step);
SAME_PLACE(lbc_result_row, mean_plan_time_s);
NOT_SMALLER(lbc_result_row);
SAME_PLACE(lbc_model_callbacks, name);
SAME_PLACE(lbc_model_callbacks, num_actions);
SAME_PLACE(lbc_model_callbacks, discount);
SAME_PLACE(lbc_model_callbacks, max_steps);
SAME_PLACE(lbc_model_callbacks, sample_initial_state);
SAME_PLACE(lbc_model_callbacks, step);
SAME_PLACE(lbc_model_callbacks, obs_log_density);
SAME_PLACE(lbc_model_callbacks, heuristic);
SAME_PLACE(lbc_model_callbacks, sample_consistent_states);
SAME_PLACE(lbc_model_callbacks, payload_free);
SAME_PLACE(lbc_model_callbacks, has_reward_bounds);
SAME_PLACE(lbc_model_callbacks, particle_lower_bound_action);
SAME_PLACE(lbc_model_callbacks, observation_hi);
NOT_SMALLER(lbc_model_callbacks);

enum { kCanary = 0xAB, kTail = 32 };

/* A version-1 struct followed by bytes the library must never touch. */
#define BOXED(T)               \
  struct {                     \
    T##_v1 v;                  \
    unsigned char tail[kTail]; \
  }

static int untouched(const unsigned char* bytes, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (bytes[i] != kCanary) return 0;
  return 1;
}

static char expected[256];

static const char* newer_message(const char* fn, const char* type, size_t size, size_t lib_size) {
  snprintf(expected, sizeof expected,
           "%s: %s struct_size %zu is newer than this library (%s, size %zu): link a newer "
           "liblabecop",
           fn, type, size, lbc_version_string(), lib_size);
  return expected;
}

static const char* older_message(const char* fn, const char* type, size_t size, size_t first) {
  snprintf(expected, sizeof expected,
           "%s: %s struct_size %zu is smaller than its first version (size %zu): fill the struct "
           "with its init function, passing sizeof",
           fn, type, size, first);
  return expected;
}

static void test_init_functions(void) {
  unsigned char buf[512];
  /* Every init function takes its version-1 size and records it. */
  memset(buf, kCanary, sizeof buf);
  CHECK_OK(lbc_model_info_init((lbc_model_info*)buf, sizeof(lbc_model_info_v1)));
  CHECK(((lbc_model_info_v1*)buf)->struct_size == sizeof(lbc_model_info_v1));
  CHECK(untouched(buf + sizeof(lbc_model_info_v1), kTail));
  CHECK_OK(lbc_budget_init((lbc_budget*)buf, sizeof(lbc_budget_v1)));
  CHECK(((lbc_budget_v1*)buf)->struct_size == sizeof(lbc_budget_v1));
  CHECK_OK(lbc_plan_stats_init((lbc_plan_stats*)buf, sizeof(lbc_plan_stats_v1)));
  CHECK(((lbc_plan_stats_v1*)buf)->action == -1);
  CHECK_OK(lbc_belief_info_init((lbc_belief_info*)buf, sizeof(lbc_belief_info_v1)));
  CHECK_OK(lbc_run_stats_init((lbc_run_stats*)buf, sizeof(lbc_run_stats_v1)));
  CHECK_OK(lbc_result_row_init((lbc_result_row*)buf, sizeof(lbc_result_row_v1)));
  CHECK(((lbc_result_row_v1*)buf)->struct_size == sizeof(lbc_result_row_v1));

  /* A newer (larger) struct than the library's is refused and left alone. */
  const size_t newer = sizeof(lbc_budget) + 8;
  memset(buf, kCanary, sizeof buf);
  CHECK_FAILS_WITH(lbc_budget_init((lbc_budget*)buf, newer), LBC_EINVAL,
                   newer_message("lbc_budget_init", "lbc_budget", newer, sizeof(lbc_budget)));
  CHECK(untouched(buf, sizeof buf));
  CHECK_FAILS_WITH(lbc_result_row_init((lbc_result_row*)buf, sizeof(lbc_result_row) + 1),
                   LBC_EINVAL,
                   newer_message("lbc_result_row_init", "lbc_result_row",
                                 sizeof(lbc_result_row) + 1, sizeof(lbc_result_row)));
  CHECK(untouched(buf, sizeof buf));

  /* A size that ends between the fields of version 1 is older than any version. */
  const size_t between = offsetof(lbc_budget, steps_left);
  CHECK_FAILS_WITH(lbc_budget_init((lbc_budget*)buf, between), LBC_EINVAL,
                   older_message("lbc_budget_init", "lbc_budget", between, sizeof(lbc_budget_v1)));
  CHECK(untouched(buf, sizeof buf));
  CHECK_FAILS_WITH(lbc_model_info_init(NULL, sizeof(lbc_model_info)), LBC_EINVAL,
                   "lbc_model_info_init: the struct is NULL");
}

static void test_model_info(const lbc_model* m) {
  BOXED(lbc_model_info) box;
  memset(&box, kCanary, sizeof box);
  CHECK_OK(lbc_model_info_init((lbc_model_info*)&box.v, sizeof box.v));
  CHECK_OK(lbc_model_get_info(m, (lbc_model_info*)&box.v));
  CHECK(box.v.state_dim == 1 && box.v.obs_dim == 1 && box.v.num_actions == 5);
  CHECK(box.v.discount == 0.95 && box.v.max_steps == 40 && box.v.has_heuristic == 1);
  CHECK(untouched(box.tail, kTail));

  /* A struct_size set by hand beyond the library's is refused at use too. */
  box.v.struct_size = (uint32_t)(sizeof(lbc_model_info) + 16);
  CHECK_FAILS_WITH(lbc_model_get_info(m, (lbc_model_info*)&box.v), LBC_EINVAL,
                   newer_message("lbc_model_get_info", "lbc_model_info",
                                 sizeof(lbc_model_info) + 16, sizeof(lbc_model_info)));
  box.v.struct_size = 0; /* never initialised */
  CHECK_FAILS_WITH(
      lbc_model_get_info(m, (lbc_model_info*)&box.v), LBC_EINVAL,
      older_message("lbc_model_get_info", "lbc_model_info", 0, sizeof(lbc_model_info_v1)));
}

/* Plans one step with a version-1 budget and reads version-1 statistics and
   belief info; the plan equals one made with today's structs. */
static void test_planner_structs(const lbc_model* m) {
  lbc_planner* p = NULL;
  lbc_planner* q = NULL;
  CHECK_OK(lbc_planner_create(&p, m, "labecop", NULL, 7));
  CHECK_OK(lbc_planner_create(&q, m, "labecop", NULL, 7));
  CHECK_OK(lbc_planner_reset(p, 200));
  CHECK_OK(lbc_planner_reset(q, 200));

  lbc_budget_v1 old_budget;
  CHECK_OK(lbc_budget_init((lbc_budget*)&old_budget, sizeof old_budget));
  old_budget.episodes = 300;
  lbc_budget budget;
  CHECK_OK(lbc_budget_init(&budget, sizeof budget));
  budget.episodes = 300;
  int a_old = -1, a_new = -2;
  CHECK_OK(lbc_planner_plan(p, (const lbc_budget*)&old_budget, &a_old));
  CHECK_OK(lbc_planner_plan(q, &budget, &a_new));
  CHECK(a_old == a_new);

  budget.struct_size = (uint32_t)(sizeof(lbc_budget) + 8);
  CHECK_FAILS_WITH(
      lbc_planner_plan(q, &budget, &a_new), LBC_EINVAL,
      newer_message("lbc_planner_plan", "lbc_budget", sizeof(lbc_budget) + 8, sizeof(lbc_budget)));

  BOXED(lbc_plan_stats) stats;
  memset(&stats, kCanary, sizeof stats);
  CHECK_OK(lbc_plan_stats_init((lbc_plan_stats*)&stats.v, sizeof stats.v));
  double q_values[5];
  CHECK_OK(lbc_planner_get_stats(p, (lbc_plan_stats*)&stats.v, q_values, NULL, 5));
  CHECK(stats.v.action == a_old && stats.v.episodes == 300 && stats.v.num_actions == 5);
  CHECK(untouched(stats.tail, kTail));

  BOXED(lbc_belief_info) belief;
  memset(&belief, kCanary, sizeof belief);
  CHECK_OK(lbc_belief_info_init((lbc_belief_info*)&belief.v, sizeof belief.v));
  CHECK_OK(lbc_planner_belief_info(p, (lbc_belief_info*)&belief.v));
  CHECK(belief.v.particles == 200 && belief.v.state_dim == 1 && belief.v.depleted == 0);
  CHECK(untouched(belief.tail, kTail));

  lbc_planner_free(p);
  lbc_planner_free(q);
}

/* Plans two steps of a real LightDark1D run with LABECOP's episode reuse on and reads
   the statistics with a version-1 struct (no reused_episodes: nothing past it is written)
   and with today's (version 2: the kept episodes). */
static void plan_two_steps(lbc_planner* p, const lbc_model* m) {
  lbc_rng* world = NULL;
  CHECK_OK(lbc_rng_create(&world, 11));
  CHECK_OK(lbc_planner_reset(p, 200));
  double s[1], s2[1], o[1];
  CHECK_OK(lbc_model_sample_initial_state(m, world, s, 1));
  lbc_budget budget;
  CHECK_OK(lbc_budget_init(&budget, sizeof budget));
  budget.episodes = 300;
  int a = -1;
  CHECK_OK(lbc_planner_plan(p, &budget, &a));
  CHECK_OK(lbc_model_step(m, s, 1, a, world, s2, 1, o, 1, NULL, NULL));
  CHECK_OK(lbc_planner_update(p, a, o, 1));
  CHECK_OK(lbc_planner_plan(p, &budget, &a));
  lbc_rng_free(world);
}

static void test_plan_stats_versions(const lbc_model* m) {
  /* Before any plan the field is written as 0 too. */
  lbc_planner* p = NULL;
  CHECK_OK(lbc_planner_create(&p, m, "labecop",
                              "c = 20.0\nreuse_episodes = true\nmin_reuse_ess = 0", 7));
  lbc_plan_stats now;
  CHECK_OK(lbc_plan_stats_init(&now, sizeof now));
  CHECK(now.struct_size == sizeof(lbc_plan_stats) && now.reused_episodes == 0);
  now.reused_episodes = -5;
  CHECK_OK(lbc_planner_get_stats(p, &now, NULL, NULL, 0));
  CHECK(now.action == -1 && now.reused_episodes == 0);

  plan_two_steps(p, m);
  CHECK_OK(lbc_planner_get_stats(p, &now, NULL, NULL, 0));
  CHECK(now.episodes == 300);
  /* The kept part of the first step's 300 episodes: some, never all (some took other
     actions first). */
  CHECK(now.reused_episodes > 0 && now.reused_episodes < 300);

  BOXED(lbc_plan_stats) old;
  memset(&old, kCanary, sizeof old);
  CHECK_OK(lbc_plan_stats_init((lbc_plan_stats*)&old.v, sizeof old.v));
  CHECK(old.v.struct_size == sizeof(lbc_plan_stats_v1));
  CHECK(untouched(old.tail, kTail));
  CHECK_OK(lbc_planner_get_stats(p, (lbc_plan_stats*)&old.v, NULL, NULL, 0));
  CHECK(old.v.action == now.action && old.v.episodes == now.episodes &&
        old.v.max_depth_reached == now.max_depth_reached && old.v.num_actions == 5);
  CHECK(untouched(old.tail, kTail));

  /* Too large (a newer header) and too small (ends inside version 1): refused, untouched. */
  unsigned char buf[256];
  const size_t newer = sizeof(lbc_plan_stats) + 8;
  const size_t between = offsetof(lbc_plan_stats, num_actions);
  memset(buf, kCanary, sizeof buf);
  CHECK_FAILS_WITH(
      lbc_plan_stats_init((lbc_plan_stats*)buf, newer), LBC_EINVAL,
      newer_message("lbc_plan_stats_init", "lbc_plan_stats", newer, sizeof(lbc_plan_stats)));
  CHECK_FAILS_WITH(
      lbc_plan_stats_init((lbc_plan_stats*)buf, between), LBC_EINVAL,
      older_message("lbc_plan_stats_init", "lbc_plan_stats", between, sizeof(lbc_plan_stats_v1)));
  CHECK(untouched(buf, sizeof buf));
  now.struct_size = (uint32_t)newer;
  now.episodes = -1;
  CHECK_FAILS_WITH(
      lbc_planner_get_stats(p, &now, NULL, NULL, 0), LBC_EINVAL,
      newer_message("lbc_planner_get_stats", "lbc_plan_stats", newer, sizeof(lbc_plan_stats)));
  CHECK(now.episodes == -1);
  now.struct_size = (uint32_t)between;
  CHECK_FAILS_WITH(
      lbc_planner_get_stats(p, &now, NULL, NULL, 0), LBC_EINVAL,
      older_message("lbc_planner_get_stats", "lbc_plan_stats", between, sizeof(lbc_plan_stats_v1)));
  CHECK(now.episodes == -1);
  lbc_planner_free(p);

  /* Another solver keeps nothing: 0. */
  CHECK_OK(lbc_planner_create(&p, m, "pomcp", NULL, 7));
  plan_two_steps(p, m);
  CHECK_OK(lbc_plan_stats_init(&now, sizeof now));
  now.reused_episodes = -5;
  CHECK_OK(lbc_planner_get_stats(p, &now, NULL, NULL, 0));
  CHECK(now.episodes == 300 && now.reused_episodes == 0);
  lbc_planner_free(p);
}

static int progress_calls = 0;

/* A callback compiled against version 1 reads only version 1's fields. */
static int on_progress(const lbc_progress* p, void* payload) {
  (void)payload;
  const lbc_progress_v1* v1 = (const lbc_progress_v1*)p;
  CHECK(v1->struct_size >= sizeof(lbc_progress_v1));
  CHECK(v1->total == 2 && v1->done >= 1 && strcmp(v1->solver, "pomcp") == 0);
  ++progress_calls;
  return 0;
}

static void test_experiment_structs(void) {
  const char* text =
      "[model]\nscenario = \"light_dark_1d\"\n[[solver]]\nname = \"pomcp\"\n"
      "[planning]\nepisodes = 50\nparticles = 100\n[experiment]\nruns = 2\nmax_steps = 5\n"
      "threads = 1\n";
  lbc_experiment* e = NULL;
  CHECK_OK(lbc_experiment_open_text(&e, text, "versions.toml"));
  CHECK_OK(lbc_experiment_run(e, on_progress, NULL));
  CHECK(progress_calls == 2);

  BOXED(lbc_run_stats) stats;
  memset(&stats, kCanary, sizeof stats);
  CHECK_OK(lbc_run_stats_init((lbc_run_stats*)&stats.v, sizeof stats.v));
  CHECK_OK(lbc_experiment_run_stats(e, (lbc_run_stats*)&stats.v));
  CHECK(stats.v.new_runs == 2 && stats.v.failed_runs == 0 && stats.v.threads == 1);
  CHECK(untouched(stats.tail, kTail));

  BOXED(lbc_result_row) row;
  memset(&row, kCanary, sizeof row);
  CHECK_OK(lbc_result_row_init((lbc_result_row*)&row.v, sizeof row.v));
  CHECK_OK(lbc_experiment_result(e, 0, (lbc_result_row*)&row.v));
  CHECK(strcmp(row.v.solver, "pomcp") == 0 && row.v.runs == 2 && isfinite(row.v.mean));
  CHECK(untouched(row.tail, kTail));

  row.v.struct_size = (uint32_t)(sizeof(lbc_result_row) + 8);
  CHECK_FAILS_WITH(lbc_experiment_result(e, 0, (lbc_result_row*)&row.v), LBC_EINVAL,
                   newer_message("lbc_experiment_result", "lbc_result_row",
                                 sizeof(lbc_result_row) + 8, sizeof(lbc_result_row)));
  lbc_experiment_free(e);
}

/* A two-state chain as version-1 callbacks: reward 1 per step, the state
   flips, observations carry nothing. */
static int chain_initial(void* payload, struct lbc_rng* rng, double* state) {
  (void)payload;
  (void)rng;
  state[0] = 0.0;
  return 0;
}

static int chain_step(void* payload, const double* state, int action, struct lbc_rng* rng,
                      double* next_state, double* obs, double* reward, int* terminal) {
  (void)payload;
  (void)action;
  (void)rng;
  next_state[0] = 1.0 - state[0];
  obs[0] = 0.0;
  *reward = 1.0;
  *terminal = 0;
  return 0;
}

static int chain_density(void* payload, const double* next_state, int action, const double* obs,
                         double* log_density) {
  (void)payload;
  (void)next_state;
  (void)action;
  (void)obs;
  *log_density = 0.0;
  return 0;
}

/* A callback table from the first header is accepted, and plans. */
static void test_callbacks_struct(void) {
  BOXED(lbc_model_callbacks) box;
  memset(&box, kCanary, sizeof box);
  CHECK_OK(lbc_model_callbacks_init((lbc_model_callbacks*)&box.v, sizeof box.v));
  CHECK(box.v.struct_size == sizeof(lbc_model_callbacks_v1) && box.v.heuristic == NULL);
  CHECK(untouched(box.tail, kTail));
  box.v.name = "chain_v1";
  box.v.state_dim = 1;
  box.v.obs_dim = 1;
  box.v.num_actions = 2;
  box.v.discount = 0.5;
  box.v.max_steps = 3;
  box.v.sample_initial_state = chain_initial;
  box.v.step = chain_step;
  box.v.obs_log_density = chain_density;
  lbc_model* m = NULL;
  CHECK_OK(lbc_model_create_callbacks(&m, (const lbc_model_callbacks*)&box.v, NULL));
  lbc_planner* p = NULL;
  CHECK_OK(lbc_planner_create(&p, m, "pomcp", NULL, 3));
  CHECK_OK(lbc_planner_reset(p, 20));
  lbc_budget budget;
  CHECK_OK(lbc_budget_init(&budget, sizeof budget));
  budget.episodes = 50;
  int action = -1;
  CHECK_OK(lbc_planner_plan(p, &budget, &action));
  CHECK(action == 0 || action == 1);
  lbc_planner_free(p);
  lbc_model_free(m);
}

int main(void) {
  test_callbacks_struct();
  test_init_functions();
  lbc_model* m = NULL;
  CHECK_OK(lbc_model_create(&m, "light_dark_1d", "max_steps = 40"));
  test_model_info(m);
  test_planner_structs(m);
  test_plan_stats_versions(m);
  lbc_model_free(m);
  test_experiment_structs();
  if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
  return failures ? 1 : 0;
}
