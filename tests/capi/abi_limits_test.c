/* The C ABI refuses what an experiment file may not hold: counts beyond the
   limits of [planning], NaN and infinities in caller states, weights and
   observations, states and observations a discrete model does not have (a
   huge or fractional index), bad budgets, and paths that are not regular files. Each
   refusal is LBC_EINVAL (or LBC_EIO for a path) with a message naming the
   argument (docs/c-api.md §Errors). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "check.h"

#define CHECK_REFUSED(call, want, text)                                                     \
  do {                                                                                      \
    lbc_clear_error();                                                                      \
    const int status_ = (call);                                                             \
    if (status_ != (want) || strstr(lbc_last_error()->message, (text)) == NULL) {           \
      fprintf(stderr, "%s:%d: %s returned %s (%s), expected %s with \"%s\"\n", __FILE__,     \
              __LINE__, #call, lbc_status_name(status_), lbc_last_error()->message,         \
              lbc_status_name(want), (text));                                               \
      ++failures;                                                                           \
    }                                                                                       \
  } while (0)

static void test_particle_counts(lbc_planner* p) {
  CHECK_REFUSED(lbc_planner_reset(p, SIZE_MAX), LBC_EINVAL,
                "lbc_planner_reset: n_particles = 18446744073709551615 is more than the limit of "
                "10000000 (the maximum of [planning] particles)");
  CHECK_REFUSED(lbc_planner_reset(p, 300000000), LBC_EINVAL,
                "n_particles = 300000000 is more than the limit of 10000000");
  CHECK_REFUSED(lbc_planner_reset(p, 0), LBC_EINVAL, "n_particles must be at least 1");
  const double state = 1.0;
  CHECK_REFUSED(lbc_planner_set_belief(p, &state, 10000001, NULL), LBC_EINVAL,
                "lbc_planner_set_belief: n_particles = 10000001 is more than the limit");
}

static void test_non_finite_values(const lbc_model* m, lbc_planner* p) {
  lbc_rng* rng = NULL;
  CHECK_OK(lbc_rng_create(&rng, 1));
  const double nan_state = NAN, inf_state = INFINITY, state = 2.0, nan_obs = NAN;
  double next = 0.0, obs = 0.0, reward = 0.0, density = 0.0;
  int terminal = 0;
  CHECK_REFUSED(lbc_model_step(m, &nan_state, 1, 0, rng, &next, 1, &obs, 1, &reward, &terminal),
                LBC_EINVAL, "lbc_model_step: state[0] is NaN; the values must be finite");
  CHECK_REFUSED(lbc_model_step(m, &inf_state, 1, 0, rng, &next, 1, &obs, 1, &reward, &terminal),
                LBC_EINVAL, "lbc_model_step: state[0] is +inf");
  CHECK_REFUSED(lbc_model_obs_log_density(m, &nan_state, 1, 0, &obs, 1, &density), LBC_EINVAL,
                "lbc_model_obs_log_density: next_state[0] is NaN");
  /* A NaN observation was blamed on the model (LBC_EMODEL). */
  CHECK_REFUSED(lbc_model_obs_log_density(m, &state, 1, 0, &nan_obs, 1, &density), LBC_EINVAL,
                "lbc_model_obs_log_density: obs[0] is NaN");
  CHECK_REFUSED(lbc_model_is_terminal(m, &inf_state, 1, &terminal), LBC_EINVAL,
                "lbc_model_is_terminal: state[0] is +inf");

  const double states[3] = {1.0, -INFINITY, 3.0};
  CHECK_REFUSED(lbc_planner_set_belief(p, states, 3, NULL), LBC_EINVAL,
                "lbc_planner_set_belief: states[1] is -inf");
  const double good[2] = {1.0, 2.0}, nan_weights[2] = {0.0, NAN}, inf_weights[2] = {INFINITY, 0};
  CHECK_REFUSED(lbc_planner_set_belief(p, good, 2, nan_weights), LBC_EINVAL,
                "lbc_planner_set_belief: log_weights[1] is NaN");
  CHECK_REFUSED(lbc_planner_set_belief(p, good, 2, inf_weights), LBC_EINVAL,
                "lbc_planner_set_belief: log_weights[0] is +inf");
  CHECK_OK(lbc_planner_set_belief(p, good, 2, NULL));
  CHECK_REFUSED(lbc_planner_update(p, 0, &nan_obs, 1), LBC_EINVAL,
                "lbc_planner_update: obs[0] is NaN; the values must be finite");
  lbc_rng_free(rng);
}

/* Discrete models keep indices in doubles; a state such as 1e300 or 2.5 was
   cast to int inside the model (undefined behaviour; out-of-bounds reads in
   tag). The fuzz target fuzz_capi_calls found it in tiger. */
static void test_states_outside_the_model(void) {
  lbc_model *tiger = NULL, *tag = NULL, *rocks = NULL, *ld = NULL, *passage = NULL;
  lbc_rng* rng = NULL;
  CHECK_OK(lbc_rng_create(&rng, 1));
  CHECK_OK(lbc_model_create(&tiger, "tiger", NULL));
  CHECK_OK(lbc_model_create(&tag, "tag", NULL));
  CHECK_OK(lbc_model_create(&rocks, "rock_sample", NULL));
  CHECK_OK(lbc_model_create(&ld, "light_dark_1d", NULL));
  CHECK_OK(lbc_model_create(&passage, "passage", NULL));
  if (!tiger || !tag || !rocks || !ld || !passage || !rng) return;
  double next[16] = {0}, obs[8] = {0}, reward = 0.0, density = 0.0;
  int terminal = 0;

  const double huge = 1e300, half = 0.5, door = 1.0;
  CHECK_REFUSED(lbc_model_step(tiger, &huge, 1, 0, rng, next, 1, obs, 1, &reward, &terminal),
                LBC_EINVAL,
                "lbc_model_step: state[0] = 1.0000000000000001e+300 is not the tiger's door "
                "(an integer in 0..1)");
  CHECK_REFUSED(lbc_model_is_terminal(tiger, &half, 1, &terminal), LBC_EINVAL,
                "lbc_model_is_terminal: state[0] = 0.5 is not the tiger's door");
  CHECK_OK(lbc_model_step(tiger, &door, 1, 0, rng, next, 1, obs, 1, &reward, &terminal));
  /* An observation outside the model's set has density 0, not an error. */
  const double odd_obs = 0.5;
  CHECK_OK(lbc_model_obs_log_density(tiger, &door, 1, 0, &odd_obs, 1, &density));
  CHECK(density == -INFINITY);

  const double tag_state[3] = {3.0, 30.0, 0.0}, tag_ok[3] = {3.0, 28.0, 0.0};
  CHECK_REFUSED(lbc_model_obs_log_density(tag, tag_state, 3, 0, obs, 1, &density), LBC_EINVAL,
                "lbc_model_obs_log_density: next_state[1] = 30 is not a cell of the opponent "
                "(an integer in 0..28)");
  CHECK_OK(lbc_model_step(tag, tag_ok, 3, 0, rng, next, 3, obs, 1, &reward, &terminal));

  const double rock_state[4] = {0.0, 3.0, 256.0, 0.0};
  CHECK_REFUSED(lbc_model_step(rocks, rock_state, 4, 0, rng, next, 4, obs, 1, &reward, &terminal),
                LBC_EINVAL, "state[2] = 256 is not a mask of good rocks (an integer in 0..255)");

  const double ld_state = 62.0, ld_terminal = 61.0;
  CHECK_REFUSED(lbc_model_step(ld, &ld_state, 1, 0, rng, next, 1, obs, 1, &reward, &terminal),
                LBC_EINVAL, "state[0] = 62 is not a position, or clamp + 1 for the terminal state");
  CHECK_OK(lbc_model_is_terminal(ld, &ld_terminal, 1, &terminal));
  CHECK(terminal == 1);

  lbc_model_info info;
  CHECK_OK(lbc_model_info_init(&info, sizeof info));
  CHECK_OK(lbc_model_get_info(passage, &info));
  CHECK_OK(lbc_model_sample_initial_state(passage, rng, next, (size_t)info.state_dim));
  next[0] += 0.3; /* off the lattice */
  CHECK_REFUSED(lbc_model_is_terminal(passage, next, (size_t)info.state_dim, &terminal), LBC_EINVAL,
                "lbc_model_is_terminal: state[0..1] = (");
  /* A move into a wall or past the goal row ends the run off the lattice: a real state. */
  next[info.state_dim - 1] = 1.0; /* collided */
  CHECK_OK(lbc_model_is_terminal(passage, next, (size_t)info.state_dim, &terminal));
  CHECK(terminal == 1);
  next[info.state_dim - 1] = 3.0;
  CHECK_REFUSED(lbc_model_is_terminal(passage, next, (size_t)info.state_dim, &terminal), LBC_EINVAL,
                "is not a status (0 alive, 1 collided, 2 goal)");

  /* Beliefs and observations given to a planner. */
  lbc_planner* p = NULL;
  CHECK_OK(lbc_planner_create(&p, tag, "pomcp", NULL, 3));
  if (p) {
    const double particles[6] = {1.0, 2.0, 0.0, 1.0, 2.5, 0.0};
    CHECK_REFUSED(lbc_planner_set_belief(p, particles, 2, NULL), LBC_EINVAL,
                  "lbc_planner_set_belief: states row 1: state[1] = 2.5 is not a cell of the "
                  "opponent");
    CHECK_OK(lbc_planner_set_belief(p, particles, 1, NULL));
    const double far_cell = 1e9;
    CHECK_REFUSED(lbc_planner_update(p, 0, &far_cell, 1), LBC_EINVAL,
                  "lbc_planner_update: obs[0] = 1000000000 is not a cell, or num_cells() for "
                  "'same cell' (an integer in 0..29)");
  }
  lbc_planner_free(p);
  lbc_model_free(passage);
  lbc_model_free(ld);
  lbc_model_free(rocks);
  lbc_model_free(tag);
  lbc_model_free(tiger);
  lbc_rng_free(rng);
}

static void test_budgets(lbc_planner* p) {
  lbc_budget b;
  int action = -1;
  CHECK_OK(lbc_budget_init(&b, sizeof b));
  b.time_s = NAN;
  CHECK_REFUSED(lbc_planner_plan(p, &b, &action), LBC_EINVAL,
                "lbc_planner_plan: budget time_s is NaN");
  b.time_s = INFINITY;
  CHECK_REFUSED(lbc_planner_plan(p, &b, &action), LBC_EINVAL,
                "budget time_s = inf is outside [0, 1e9] seconds");
  b.time_s = -1.0;
  CHECK_REFUSED(lbc_planner_plan(p, &b, &action), LBC_EINVAL,
                "budget time_s = -1.000000 is outside [0, 1e9] seconds");
  b.time_s = 0.0;
  b.episodes = -5;
  CHECK_REFUSED(lbc_planner_plan(p, &b, &action), LBC_EINVAL,
                "budget episodes = -5 is negative");
  b.episodes = 0;
  CHECK_REFUSED(lbc_planner_plan(p, &b, &action), LBC_EINVAL,
                "the budget sets neither time_s nor episodes");
  b.episodes = 20;
  CHECK_OK(lbc_planner_plan(p, &b, &action));
}

static void test_paths(void) {
  lbc_experiment* e = NULL;
  CHECK_REFUSED(lbc_experiment_open(&e, "/tmp"), LBC_EIO,
                "cannot read the experiment file '/tmp': it is a directory, not a file");
  CHECK(e == NULL);
  CHECK_REFUSED(lbc_experiment_open(&e, "/dev/zero"), LBC_EIO,
                "'/dev/zero': it is a character device, not a regular file");
  CHECK_REFUSED(lbc_experiment_open(&e, "/nonexistent/x.toml"), LBC_ENOTFOUND,
                "cannot open the experiment file '/nonexistent/x.toml': no such file");
}

/* 2^64 - 1 reaches the configuration through lbc_experiment_set_seed and
   lbc_experiment_set, and comes back in the summary. */
static void test_seeds(void) {
  const char* text =
      "[model]\nscenario = \"light_dark_1d\"\n[[solver]]\nname = \"pomcp\"\n"
      "discretisation = { kind = \"grid\", width = 1.0 }\n"
      "[planning]\ntime_s = 0\nepisodes = 5\n[experiment]\nruns = 1\nthreads = 1\nmax_steps = 2\n";
  const char* setters[2] = {"seed setter", "experiment.seed=9223372036854775808"};
  for (int i = 0; i < 2; ++i) {
    lbc_experiment* e = NULL;
    CHECK_OK(lbc_experiment_open_text(&e, text, "seeds"));
    if (i == 0)
      CHECK_OK(lbc_experiment_set_seed(e, UINT64_MAX));
    else
      CHECK_OK(lbc_experiment_set(e, setters[i]));
    CHECK_OK(lbc_experiment_run(e, NULL, NULL));
    char summary[8192];
    size_t needed = 0;
    CHECK_OK(lbc_experiment_summary_json(e, summary, sizeof summary, &needed));
    const char* want = i == 0 ? "\"seed\":18446744073709551615" : "\"seed\":9223372036854775808";
    if (strstr(summary, want) == NULL) {
      fprintf(stderr, "%s:%d: summary lacks %s: %.200s\n", __FILE__, __LINE__, want, summary);
      ++failures;
    }
    lbc_experiment_free(e);
  }
}

int main(void) {
  lbc_model* m = NULL;
  lbc_planner* p = NULL;
  CHECK_OK(lbc_model_create(&m, "light_dark_1d", NULL));
  CHECK_OK(lbc_planner_create(&p, m, "pomcp", "discretisation = { kind = \"grid\", width = 1.0 }",
                              7));
  if (m && p) {
    test_particle_counts(p);
    test_non_finite_values(m, p);
    test_budgets(p);
  }
  lbc_planner_free(p);
  lbc_model_free(m);
  test_states_outside_the_model();
  test_paths();
  test_seeds();
  if (failures) fprintf(stderr, "%d failure(s)\n", failures);
  return failures ? 1 : 0;
}
