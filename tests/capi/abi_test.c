/* The C ABI from C11: normal use and misuse. Every misuse must come back as
   an error status with a message, never as a crash or an abort. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

/* The call fails with `code` and leaves a non-empty message. */
#define CHECK_ERROR(call, want)                                                               \
  do {                                                                                        \
    lbc_clear_error();                                                                        \
    const int status_ = (call);                                                               \
    if (status_ != (want)) {                                                                  \
      fprintf(stderr, "%s:%d: %s returned %s, expected %s (%s)\n", __FILE__, __LINE__, #call, \
              lbc_status_name(status_), lbc_status_name(want), lbc_last_error()->message);    \
      ++failures;                                                                             \
    } else if (lbc_last_error()->code != (want) || lbc_last_error()->message[0] == '\0') {    \
      fprintf(stderr, "%s:%d: %s left no message\n", __FILE__, __LINE__, #call);              \
      ++failures;                                                                             \
    }                                                                                         \
  } while (0)

static int log_calls = 0;
static void on_log(int level, const char* message, void* payload) {
  (void)level;
  (void)message;
  ++*(int*)payload;
}

static int cancel_at_first(const lbc_progress* p, void* payload) {
  (void)payload;
  return p->done >= 1;
}

static void test_version_and_errors(void) {
  CHECK(lbc_version_number() == LBC_VERSION_NUMBER);
  CHECK(strcmp(lbc_version_string(), LBC_VERSION_STRING) == 0);
  CHECK(lbc_abi_version() == LBC_ABI_VERSION);
  CHECK(LBC_VERSION_CHECK(0, 1, 0));
  CHECK(strstr(lbc_build_info(), "labecop") != NULL);
  lbc_clear_error();
  CHECK(lbc_last_error()->code == LBC_OK);
  CHECK(lbc_last_error()->message[0] == '\0');
  CHECK(strcmp(lbc_status_name(LBC_ECONFIG), "LBC_ECONFIG") == 0);
  CHECK(strcmp(lbc_status_name(12345), "LBC_E?") == 0);
}

static void test_registry(void) {
  size_t needed = 0;
  char small[8];
  CHECK_ERROR(lbc_registry_json(NULL, 0, &needed), LBC_EBUFSIZE);
  CHECK(needed > 100);
  CHECK_ERROR(lbc_registry_json(small, sizeof small, &needed), LBC_EBUFSIZE);
  CHECK(small[0] == '\0');
  char* buf = malloc(needed);
  CHECK_OK(lbc_registry_json(buf, needed, NULL));
  CHECK(strlen(buf) + 1 == needed);
  CHECK(strstr(buf, "\"name\":\"light_dark_1d\"") != NULL);
  CHECK(strstr(buf, "\"name\":\"labecop\"") != NULL);
  CHECK(strstr(buf, "\"type\":\"real\"") != NULL);
  free(buf);
}

static void test_model(void) {
  lbc_model* m = NULL;
  CHECK_ERROR(lbc_model_create(NULL, "light_dark_1d", NULL), LBC_EINVAL);
  CHECK_ERROR(lbc_model_create(&m, NULL, NULL), LBC_EINVAL);
  CHECK_ERROR(lbc_model_create(&m, "light_drak_1d", NULL), LBC_ENOTFOUND);
  CHECK(strstr(lbc_last_error()->message, "did you mean 'light_dark_1d'") != NULL);
  CHECK(m == NULL);
  CHECK_ERROR(lbc_model_create(&m, "light_dark_1d", "light = \"far\""), LBC_ECONFIG);
  CHECK(lbc_last_error()->line == 1 && lbc_last_error()->column == 9);
  CHECK(lbc_last_error()->file != NULL);
  CHECK_ERROR(lbc_model_create(&m, "light_dark_1d", "\nbogus = 1"), LBC_ECONFIG);
  CHECK(lbc_last_error()->line == 2);
  CHECK(strstr(lbc_last_error()->message, "unknown key 'bogus'") != NULL);
  CHECK_ERROR(lbc_model_create(&m, "light_dark_1d", "light = [1"), LBC_ECONFIG);
  {
    /* Without Lua the build says so; with it, the file is missing. */
    const int st = lbc_model_create_script(&m, "/nonexistent/model.lua", NULL);
    CHECK(st == LBC_EUNSUPPORTED || st == LBC_ENOTFOUND || st == LBC_ESCRIPT || st == LBC_EIO);
    CHECK(lbc_last_error()->message[0] != '\0');
  }
  CHECK(m == NULL);

  CHECK_OK(lbc_model_create(&m, "light_dark_1d", "max_steps = 40"));
  lbc_model_info info;
  CHECK_ERROR(lbc_model_info_init(&info, 4), LBC_EINVAL);
  info.struct_size = 0;
  CHECK_ERROR(lbc_model_get_info(m, &info), LBC_EINVAL);
  CHECK_OK(lbc_model_info_init(&info, sizeof info));
  CHECK_ERROR(lbc_model_get_info(NULL, &info), LBC_EINVAL);
  CHECK_OK(lbc_model_get_info(m, &info));
  CHECK(info.state_dim == 1 && info.obs_dim == 1 && info.num_actions == 5);
  CHECK(info.discount == 0.95);
  CHECK(info.max_steps == 40);
  CHECK(info.has_heuristic == 1);

  char name[32];
  size_t needed = 0;
  CHECK_OK(lbc_model_name(m, name, sizeof name, &needed));
  CHECK(strcmp(name, "light_dark_1d") == 0 && needed == 14);
  CHECK_ERROR(lbc_model_action_name(m, 2, name, 1, &needed), LBC_EBUFSIZE);
  CHECK(needed == 2);
  CHECK_OK(lbc_model_action_name(m, 4, name, sizeof name, NULL));
  CHECK(strcmp(name, "+10") == 0);
  CHECK_ERROR(lbc_model_action_name(m, 5, name, sizeof name, NULL), LBC_EINVAL);
  CHECK_ERROR(lbc_model_action_name(m, -1, name, sizeof name, NULL), LBC_EINVAL);

  lbc_rng* rng = NULL;
  CHECK_ERROR(lbc_rng_create(NULL, 1), LBC_EINVAL);
  CHECK_OK(lbc_rng_create(&rng, 7));
  double s[1], s2[1], o[1], reward = 0.0, two[2];
  int terminal = -1;
  CHECK_ERROR(lbc_model_sample_initial_state(m, rng, two, 2), LBC_EINVAL);
  CHECK_ERROR(lbc_model_sample_initial_state(m, NULL, s, 1), LBC_EINVAL);
  CHECK_OK(lbc_model_sample_initial_state(m, rng, s, 1));
  CHECK(s[0] >= -30 && s[0] <= 30 && s[0] == floor(s[0]));
  CHECK_ERROR(lbc_model_step(m, s, 1, 9, rng, s2, 1, o, 1, &reward, &terminal), LBC_EINVAL);
  CHECK_ERROR(lbc_model_step(m, s, 1, 3, rng, s2, 1, o, 2, &reward, &terminal), LBC_EINVAL);
  CHECK_ERROR(lbc_model_step(m, NULL, 1, 3, rng, s2, 1, o, 1, &reward, &terminal), LBC_EINVAL);
  s[0] = 3.0;
  CHECK_OK(lbc_model_step(m, s, 1, 3, rng, s2, 1, o, 1, &reward, &terminal));
  CHECK(s2[0] == 4.0 && reward == -1.0 && terminal == 0);
  double logz = 0.0;
  CHECK_OK(lbc_model_obs_log_density(m, s2, 1, 3, o, 1, &logz));
  CHECK(isfinite(logz));
  CHECK_ERROR(lbc_model_obs_log_density(m, s2, 1, 3, o, 0, &logz), LBC_EINVAL);
  CHECK_OK(lbc_model_is_terminal(m, s2, 1, &terminal));
  CHECK(terminal == 0);
  s[0] = 0.0;
  CHECK_OK(lbc_model_step(m, s, 1, 2, rng, s2, 1, o, 1, NULL, &terminal));
  CHECK(terminal == 1);

  lbc_rng_free(rng);
  lbc_model_free(m);
  lbc_model_free(NULL);
  lbc_rng_free(NULL);
}

/* Plays one episode of LightDark1D through the ABI; returns its discounted
   return and writes the actions taken. */
static double play(const lbc_model* m, uint64_t seed, int* actions, int max_steps) {
  lbc_planner* p = NULL;
  lbc_rng* world = NULL;
  double ret = 0.0, discount = 1.0;
  CHECK_OK(lbc_planner_create(&p, m, "labecop", "c = 20.0", seed));
  CHECK_OK(lbc_rng_create(&world, lbc_derive_seed(seed, 1)));
  CHECK_OK(lbc_planner_reset(p, 300));
  double s[1], s2[1], o[1], r;
  int terminal = 0;
  CHECK_OK(lbc_model_sample_initial_state(m, world, s, 1));
  lbc_budget b;
  lbc_budget_init(&b, sizeof b);
  b.episodes = 50;
  for (int t = 0; t < max_steps; ++t) {
    int a = -1;
    CHECK_OK(lbc_planner_plan(p, &b, &a));
    actions[t] = a;
    CHECK_OK(lbc_model_step(m, s, 1, a, world, s2, 1, o, 1, &r, &terminal));
    ret += discount * r;
    discount *= 0.95;
    if (terminal) {
      for (int k = t + 1; k < max_steps; ++k) actions[k] = -1;
      break;
    }
    CHECK_OK(lbc_planner_update(p, a, o, 1));
    s[0] = s2[0];
  }
  lbc_rng_free(world);
  lbc_planner_free(p);
  return ret;
}

static void test_planner(void) {
  lbc_model* m = NULL;
  CHECK_OK(lbc_model_create(&m, "light_dark_1d", NULL));
  lbc_planner* p = NULL;
  CHECK_ERROR(lbc_planner_create(&p, NULL, "labecop", NULL, 1), LBC_EINVAL);
  CHECK_ERROR(lbc_planner_create(&p, m, "labecopp", NULL, 1), LBC_ENOTFOUND);
  CHECK(strstr(lbc_last_error()->message, "did you mean 'labecop'") != NULL);
  CHECK_ERROR(lbc_planner_create(&p, m, "labecop", "c = -3", 1), LBC_ECONFIG);
  CHECK_ERROR(lbc_planner_create(&p, m, "labecop", "ucb = 3", 1), LBC_ECONFIG);
  CHECK(p == NULL);
  CHECK_OK(lbc_planner_create(&p, m, "labecop", "c = 20", 5));

  int action = -1;
  lbc_budget b;
  memset(&b, 0, sizeof b);
  b.episodes = 20;
  CHECK_ERROR(lbc_planner_plan(p, &b, &action), LBC_EINVAL); /* struct_size not set */
  CHECK_OK(lbc_budget_init(&b, sizeof b));
  b.episodes = 20;
  CHECK_ERROR(lbc_planner_plan(p, &b, &action), LBC_EINVAL); /* no belief yet */
  CHECK_ERROR(lbc_planner_reset(p, 0), LBC_EINVAL);
  CHECK_ERROR(lbc_planner_reset(NULL, 10), LBC_EINVAL);
  CHECK_OK(lbc_planner_reset(p, 400));
  b.episodes = 0;
  CHECK_ERROR(lbc_planner_plan(p, &b, &action), LBC_EINVAL); /* no limit */
  b.episodes = 20;
  CHECK_ERROR(lbc_planner_plan(NULL, &b, &action), LBC_EINVAL);
  CHECK_ERROR(lbc_planner_plan(p, NULL, &action), LBC_EINVAL);
  CHECK_OK(lbc_planner_plan(p, &b, &action));
  CHECK(action >= 0 && action < 5);

  lbc_plan_stats st;
  CHECK_OK(lbc_plan_stats_init(&st, sizeof st));
  double q[5], w[5];
  CHECK_ERROR(lbc_planner_get_stats(p, &st, q, w, 3), LBC_EBUFSIZE);
  CHECK(st.num_actions == 5);
  CHECK_OK(lbc_planner_get_stats(p, &st, q, w, 5));
  CHECK(st.action == action);
  CHECK(st.episodes == 20);
  CHECK(st.max_depth_reached >= 1);
  double total_weight = 0.0;
  for (int a = 0; a < 5; ++a) total_weight += w[a];
  CHECK(total_weight > 0.0);
  CHECK_OK(lbc_planner_get_stats(p, &st, NULL, NULL, 0));

  const double obs[2] = {10.0, 0.0};
  CHECK_ERROR(lbc_planner_update(p, 7, obs, 1), LBC_EINVAL);
  CHECK_ERROR(lbc_planner_update(p, -1, obs, 1), LBC_EINVAL);
  CHECK_ERROR(lbc_planner_update(p, 3, obs, 2), LBC_EINVAL);
  CHECK(strstr(lbc_last_error()->message, "obs has 2 values") != NULL);
  CHECK_ERROR(lbc_planner_update(p, 3, NULL, 1), LBC_EINVAL);
  CHECK_OK(lbc_planner_update(p, 3, obs, 1));

  lbc_belief_info bi;
  CHECK_OK(lbc_belief_info_init(&bi, sizeof bi));
  CHECK_OK(lbc_planner_belief_info(p, &bi));
  CHECK(bi.particles == 400 && bi.state_dim == 1);
  CHECK(bi.ess > 0.0);
  size_t n = 0;
  double states[400], logw[400];
  CHECK_ERROR(lbc_planner_belief_particles(p, states, 10, NULL, 0, &n), LBC_EBUFSIZE);
  CHECK(n == 400);
  CHECK_ERROR(lbc_planner_belief_particles(p, NULL, 0, logw, 399, &n), LBC_EBUFSIZE);
  CHECK_OK(lbc_planner_belief_particles(p, states, 400, logw, 400, &n));
  /* Observing 10 at the light: the belief sits near 10. */
  double mean = 0.0;
  for (size_t i = 0; i < n; ++i) mean += states[i] / (double)n;
  CHECK(fabs(mean - 10.0) < 1.5);

  const double host_states[3] = {1.0, 2.0, 3.0};
  const double bad_w[3] = {-INFINITY, -INFINITY, -INFINITY};
  CHECK_ERROR(lbc_planner_set_belief(p, host_states, 3, bad_w), LBC_EINVAL);
  CHECK_ERROR(lbc_planner_set_belief(p, host_states, 0, NULL), LBC_EINVAL);
  CHECK_OK(lbc_planner_set_belief(p, host_states, 3, NULL));
  CHECK_OK(lbc_planner_belief_particles(p, NULL, 0, NULL, 0, &n));
  CHECK(n == 3);
  CHECK_OK(lbc_planner_plan(p, &b, &action));

  lbc_planner_free(p);
  lbc_planner_free(NULL);

  /* The same seed plays the same episode; the model may be freed while a
     planner made from it lives. */
  int a1[30], a2[30];
  const double r1 = play(m, 99, a1, 30);
  const double r2 = play(m, 99, a2, 30);
  CHECK(r1 == r2);
  CHECK(memcmp(a1, a2, sizeof a1) == 0);

  lbc_planner* orphan = NULL;
  CHECK_OK(lbc_planner_create(&orphan, m, "labecop", NULL, 3));
  lbc_model_free(m);
  CHECK_OK(lbc_planner_reset(orphan, 100));
  CHECK_OK(lbc_planner_plan(orphan, &b, &action));
  lbc_planner_free(orphan);
}

/* The CSV summary of a finished run of one solver entry without sweep. */
static void check_summary_csv(const lbc_experiment* e) {
  static const char header[] =
      "point,solver,solver_name,runs,failed,mean,ci95,std,mean_undiscounted,mean_steps,"
      "mean_episodes_per_step,median_episodes_per_step,mean_plan_time_s,se\n";
  size_t needed = 0;
  CHECK_ERROR(lbc_experiment_summary_csv(e, NULL, 0, &needed), LBC_EBUFSIZE);
  CHECK(needed > sizeof header);
  char small[8];
  CHECK_ERROR(lbc_experiment_summary_csv(e, small, sizeof small, &needed), LBC_EBUFSIZE);
  CHECK(small[0] == '\0');
  char* csv = malloc(needed);
  CHECK_OK(lbc_experiment_summary_csv(e, csv, needed, NULL));
  CHECK(strlen(csv) + 1 == needed);
  CHECK(strncmp(csv, header, sizeof header - 1) == 0);
  CHECK(strncmp(csv + sizeof header - 1, ",labecop,labecop,2,0,", 21) == 0);
  CHECK(csv[needed - 2] == '\n');
  free(csv);
  CHECK_ERROR(lbc_experiment_summary_csv(NULL, NULL, 0, &needed), LBC_EINVAL);
}

static void test_experiment(void) {
  lbc_experiment* e = NULL;
  CHECK_ERROR(lbc_experiment_open(&e, "/nonexistent/e.toml"), LBC_ENOTFOUND);
  CHECK_ERROR(lbc_experiment_open(NULL, "x.toml"), LBC_EINVAL);
  CHECK_ERROR(lbc_experiment_open_text(&e, NULL, NULL), LBC_EINVAL);

  const char* bad =
      "[model]\n"
      "scenario = \"light_dark_1d\"\n"
      "[[solver]]\n"
      "name = \"labecop\"\n"
      "cc = 20\n"
      "[planning]\n"
      "episodes = \"many\"\n";
  CHECK_OK(lbc_experiment_open_text(&e, bad, "bad.toml"));
  int n_errors = 0;
  CHECK_ERROR(lbc_experiment_check(e, &n_errors), LBC_ECONFIG);
  CHECK(n_errors == 2);
  CHECK(strstr(lbc_last_error()->message, "bad.toml:5:1: error: unknown key 'cc'") != NULL);
  CHECK(strstr(lbc_last_error()->message, "bad.toml:7:12: error: 'episodes'") != NULL);
  CHECK(lbc_last_error()->line == 5 && lbc_last_error()->column == 1);
  CHECK(strcmp(lbc_last_error()->file, "bad.toml") == 0);
  char report[4096];
  CHECK_OK(lbc_experiment_report(e, report, sizeof report, NULL));
  CHECK(strstr(report, "    cc = 20\n    ^\n") != NULL);
  CHECK_ERROR(lbc_experiment_run(e, NULL, NULL), LBC_ECONFIG);
  CHECK_ERROR(lbc_experiment_summary_json(e, report, sizeof report, NULL), LBC_EINVAL);
  CHECK_ERROR(lbc_experiment_summary_csv(e, report, sizeof report, NULL), LBC_EINVAL);
  lbc_experiment_free(e);

  const char* good =
      "[model]\n"
      "scenario = \"light_dark_1d\"\n"
      "[[solver]]\n"
      "name = \"labecop\"\n"
      "c = 20.0\n"
      "[planning]\n"
      "time_s = 0\n"
      "episodes = 20\n"
      "particles = 200\n"
      "[experiment]\n"
      "runs = 3\n"
      "max_steps = 8\n";
  CHECK_OK(lbc_experiment_open_text(&e, good, "good.toml"));
  CHECK_ERROR(lbc_experiment_set(e, "no_equals"), LBC_EINVAL);
  CHECK_OK(lbc_experiment_set(e, "solver.labecop.c=25"));
  CHECK_OK(lbc_experiment_set_threads(e, 2));
  CHECK_OK(lbc_experiment_set_runs(e, 2));
  CHECK_OK(lbc_experiment_check(e, &n_errors));
  CHECK(n_errors == 0);
  size_t needed = 0;
  CHECK_ERROR(lbc_experiment_effective_config(e, NULL, 0, &needed), LBC_EBUFSIZE);
  char* effective = malloc(needed);
  CHECK_OK(lbc_experiment_effective_config(e, effective, needed, NULL));
  CHECK(strstr(effective, "c = 25.0\n") != NULL);
  CHECK(strstr(effective, "runs = 2\n") != NULL);
  free(effective);

  lbc_set_log_handler(on_log, &log_calls, LBC_LOG_INFO);
  CHECK_OK(lbc_experiment_run(e, NULL, NULL));
  lbc_set_log_handler(NULL, NULL, 0);
  CHECK(log_calls > 0);
  lbc_run_stats rs;
  CHECK_OK(lbc_run_stats_init(&rs, sizeof rs));
  CHECK_OK(lbc_experiment_run_stats(e, &rs));
  CHECK(rs.new_runs == 2 && rs.failed_runs == 0 && rs.cancelled == 0 && rs.threads == 2);
  size_t rows = 0;
  CHECK_OK(lbc_experiment_result_count(e, &rows));
  CHECK(rows == 1);
  lbc_result_row row;
  CHECK_OK(lbc_result_row_init(&row, sizeof row));
  CHECK_ERROR(lbc_experiment_result(e, 1, &row), LBC_EINVAL);
  CHECK_OK(lbc_experiment_result(e, 0, &row));
  CHECK(strcmp(row.solver, "labecop") == 0);
  CHECK(row.runs == 2 && row.failed == 0);
  CHECK(isfinite(row.mean) && isfinite(row.ci95));
  CHECK(row.mean_episodes_per_step == 20.0);
  CHECK(row.mean_steps >= 1.0 && row.mean_steps <= 8.0);
  char summary[2048];
  CHECK_ERROR(lbc_experiment_summary_json(e, summary, 10, &needed), LBC_EBUFSIZE);
  CHECK_OK(lbc_experiment_summary_json(e, summary, sizeof summary, NULL));
  CHECK(strncmp(summary, "{\"model\":\"light_dark_1d\",\"runs\":2,\"seed\":1,\"results\":[", 53) ==
        0);
  check_summary_csv(e);
  /* One solver entry: no pair to compare. */
  CHECK_OK(lbc_experiment_paired_json(e, summary, sizeof summary, NULL));
  CHECK(strcmp(summary, "[]") == 0);
  CHECK_OK(lbc_experiment_paired_csv(e, summary, sizeof summary, NULL));
  CHECK(strcmp(summary, "point,solver_a,solver_b,runs,mean_difference,ci95,std,se\n") == 0);

  /* Shares: out-of-range shards and run ranges are refused where they are set. */
  CHECK_ERROR(lbc_experiment_set_shard(e, 0, 4), LBC_EINVAL);
  CHECK_ERROR(lbc_experiment_set_shard(e, 5, 4), LBC_EINVAL);
  CHECK_ERROR(lbc_experiment_set_run_range(e, 3, 3), LBC_EINVAL);
  CHECK_ERROR(lbc_experiment_select_point(e, NULL), LBC_EINVAL);
  CHECK_OK(lbc_experiment_set_shard(e, 2, 2));
  CHECK_OK(lbc_experiment_run(e, NULL, NULL));
  CHECK_OK(lbc_experiment_run_stats(e, &rs));
  CHECK(rs.new_runs == 1); /* run 1 of runs 0 and 1 */
  CHECK_OK(lbc_experiment_set_shard(e, 1, 1));
  CHECK_OK(lbc_experiment_select_point(e, "7"));
  CHECK_ERROR(lbc_experiment_run(e, NULL, NULL), LBC_ENOTFOUND);
  lbc_experiment_free(e);
  CHECK_OK(lbc_experiment_open_text(&e, good, "good.toml"));
  CHECK_OK(lbc_experiment_set_threads(e, 2));
  CHECK_OK(lbc_experiment_set_runs(e, 2));
  CHECK_OK(lbc_experiment_set(e, "solver.labecop.c=25"));

  /* Opening result files. */
  lbc_experiment* merged = NULL;
  CHECK_ERROR(lbc_experiment_open_results(&merged, NULL, 0), LBC_EINVAL);
  const char* missing[] = {"/nonexistent/runs.jsonl"};
  CHECK_ERROR(lbc_experiment_open_results(&merged, missing, 1), LBC_EIO);
  CHECK(merged == NULL);
  CHECK(strstr(lbc_last_error()->message, "/nonexistent/runs.jsonl") != NULL);

  /* A progress callback that returns nonzero cancels. */
  CHECK_OK(lbc_experiment_set_threads(e, 1));
  CHECK_ERROR(lbc_experiment_run(e, cancel_at_first, NULL), LBC_ECANCELLED);
  CHECK_OK(lbc_experiment_run_stats(e, &rs));
  CHECK(rs.new_runs == 1 && rs.cancelled == 1);

  /* An unknown solver label fails the run cleanly. */
  CHECK_OK(lbc_experiment_select_solver(e, "pomcp_fast"));
  CHECK_ERROR(lbc_experiment_run(e, NULL, NULL), LBC_ENOTFOUND);
  lbc_experiment_free(e);
  lbc_experiment_free(NULL);

  /* Setters refuse a NULL experiment. */
  CHECK_ERROR(lbc_experiment_set_seed(NULL, 1), LBC_EINVAL);
  CHECK_ERROR(lbc_experiment_set_output(NULL, "x.jsonl"), LBC_EINVAL);
  CHECK_ERROR(lbc_experiment_cancel(NULL), LBC_EINVAL);
  CHECK_ERROR(lbc_experiment_check(NULL, NULL), LBC_EINVAL);
}

int main(void) {
  test_version_and_errors();
  test_registry();
  test_model();
  test_planner();
  test_experiment();
  if (failures) {
    fprintf(stderr, "%d check(s) failed\n", failures);
    return 1;
  }
  printf("all C ABI checks passed\n");
  return 0;
}
