/* Host models (lbc_model_create_callbacks) through the C ABI: the light-dark
   problem as C callbacks plans exactly as the native scenario under all five
   solvers, an experiment over it gives the same runs at 1 and 2 threads (with
   one payload per instance and with a shared one), and failing callbacks
   become LBC_EMODEL errors naming the callback while other runs finish; the
   result file of a host model is summarised with no model bound. */
#include <labecop/labecop.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "light_dark_callbacks.h"

static int failures = 0;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

#define CHECK_STATUS(call, want)                                                   \
  do {                                                                             \
    const int status_ = (call);                                                    \
    if (status_ != (want)) {                                                       \
      fprintf(stderr, "%s:%d: %s returned %s (%s), expected %s\n", __FILE__,       \
              __LINE__, #call, lbc_status_name(status_), lbc_last_error()->message, \
              lbc_status_name(want));                                              \
      ++failures;                                                                  \
    }                                                                              \
  } while (0)

#define CHECK_OK(call) CHECK_STATUS(call, LBC_OK)

#define CHECK_MESSAGE(text)                                                              \
  do {                                                                                   \
    if (!strstr(lbc_last_error()->message, (text))) {                                    \
      fprintf(stderr, "%s:%d: message \"%s\" lacks \"%s\"\n", __FILE__, __LINE__,        \
              lbc_last_error()->message, (text));                                        \
      ++failures;                                                                        \
    }                                                                                    \
  } while (0)

static const char* const kSolvers[5] = {"labecop", "pomcpow", "pomcp", "abt", "despot"};

static lbc_model* make_light_dark(light_dark_payload* payload, int gaussian, int clone) {
  lbc_model_callbacks cb;
  lbc_model* m = NULL;
  CHECK_OK(lbc_model_callbacks_init(&cb, sizeof cb));
  light_dark_callbacks(&cb, gaussian, clone);
  CHECK_OK(lbc_model_create_callbacks(&m, &cb, payload));
  return m;
}

/* One planned episode: every action, observation, reward and root Q value. */
typedef struct episode {
  int steps;
  int actions[64];
  double obs[64], rewards[64], root_q[64][5];
  int64_t episodes[64];
} episode;

static void run_episode(lbc_model* model, const char* solver, uint64_t seed, episode* out) {
  lbc_planner* p = NULL;
  lbc_rng* world = NULL;
  lbc_budget budget;
  lbc_plan_stats stats;
  double state = 0.0;
  memset(out, 0, sizeof *out);
  CHECK_OK(lbc_planner_create(&p, model, solver, NULL, seed));
  CHECK_OK(lbc_rng_create(&world, lbc_derive_seed(seed, 1)));
  if (!p || !world) return;
  CHECK_OK(lbc_planner_reset(p, 200));
  CHECK_OK(lbc_model_sample_initial_state(model, world, &state, 1));
  CHECK_OK(lbc_budget_init(&budget, sizeof budget));
  CHECK_OK(lbc_plan_stats_init(&stats, sizeof stats));
  budget.episodes = 150;
  for (int t = 0; t < 30; ++t) {
    int action = -1, terminal = 0;
    double next = 0.0, obs = 0.0, reward = 0.0;
    CHECK_OK(lbc_planner_plan(p, &budget, &action));
    CHECK_OK(lbc_planner_get_stats(p, &stats, out->root_q[t], NULL, 5));
    CHECK_OK(lbc_model_step(model, &state, 1, action, world, &next, 1, &obs, 1, &reward,
                            &terminal));
    out->actions[t] = action;
    out->obs[t] = obs;
    out->rewards[t] = reward;
    out->episodes[t] = stats.episodes;
    out->steps = t + 1;
    if (terminal) break;
    CHECK_OK(lbc_planner_update(p, action, &obs, 1));
    state = next;
  }
  lbc_planner_free(p);
  lbc_rng_free(world);
}

/* Bit-identical: NaN root values (untried actions) compare equal to NaN. */
static int same_double(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static int same_episode(const episode* a, const episode* b) {
  if (a->steps != b->steps) return 0;
  for (int t = 0; t < a->steps; ++t) {
    if (a->actions[t] != b->actions[t] || a->episodes[t] != b->episodes[t] ||
        !same_double(a->obs[t], b->obs[t]) || !same_double(a->rewards[t], b->rewards[t]))
      return 0;
    for (int k = 0; k < 5; ++k)
      if (!same_double(a->root_q[t][k], b->root_q[t][k])) return 0;
  }
  return 1;
}

/* Every solver plans on the callback model exactly as on the native one, with
   and without the Gaussian prediction callback. LABECOP alone uses it: with
   it, LABECOP caches predictions as it does for the native model (which has
   one) and plans identically; without it LABECOP evaluates log Z directly,
   which rounds differently from the cached form (docs/solvers.md, LABECOP),
   so there it must only reproduce itself. */
static void test_identity_with_native(void) {
  lbc_model* native = NULL;
  light_dark_payload payload;
  light_dark_payload_init(&payload);
  CHECK_OK(lbc_model_create(&native, "light_dark_1d", NULL));
  for (int gaussian = 0; gaussian <= 1; ++gaussian) {
    lbc_model* host = make_light_dark(&payload, gaussian, 0);
    if (!native || !host) return;
    for (int k = 0; k < 5; ++k) {
      const int direct_labecop = !gaussian && k == 0;
      episode a, b;
      run_episode(direct_labecop ? host : native, kSolvers[k], 11, &a);
      run_episode(host, kSolvers[k], 11, &b);
      CHECK(a.steps > 0);
      if (!same_episode(&a, &b)) {
        fprintf(stderr, "solver %s (gaussian %d): the callback model planned differently\n",
                kSolvers[k], gaussian);
        ++failures;
      }
      printf("%-8s gaussian %d: %d steps, first action %d, the same as %s\n", kSolvers[k],
             gaussian, a.steps, a.actions[0], direct_labecop ? "itself" : "native");
    }
    lbc_model_free(host);
  }
  CHECK(payload.overlaps == 0);
  lbc_model_free(native);
}

/* ---- experiments ---------------------------------------------------------- */

static const char* kExperiment =
    "[model]\nhost = \"ld\"\n"
    "[[solver]]\nname = \"labecop\"\n"
    "[[solver]]\nname = \"pomcpow\"\n"
    "[planning]\nepisodes = 100\ntime_s = 0\nparticles = 100\n"
    "[experiment]\nruns = 4\nseed = 5\nmax_steps = 20\n";

typedef struct run_row {
  char solver[16];
  int run;
  double discounted;
  int steps;
  int failed;
} run_row;

/* The run records of a JSON Lines result file, in (solver, run) order. */
static int read_runs(const char* path, run_row* rows, int capacity) {
  char line[8192];
  int n = 0;
  FILE* f = fopen(path, "r");
  if (!f) return 0;
  while (fgets(line, sizeof line, f) && n < capacity) {
    const char* solver = strstr(line, "\"solver\":\"");
    const char* run = strstr(line, "\"run\":");
    const char* ret = strstr(line, "\"discounted_return\":");
    const char* steps = strstr(line, "\"steps\":");
    if (!strstr(line, "\"type\":\"run\"") || !solver || !run || !ret || !steps) continue;
    run_row r;
    memset(&r, 0, sizeof r);
    sscanf(solver + 10, "%15[^\"]", r.solver);
    r.run = atoi(run + 6);
    r.discounted = strncmp(ret + 20, "null", 4) == 0 ? NAN : strtod(ret + 20, NULL);
    r.steps = atoi(steps + 8);
    r.failed = strstr(line, "\"error\":null") == NULL;
    rows[n++] = r;
  }
  fclose(f);
  /* Insertion sort: the files hold a few runs, in the order they finished. */
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0; --j) {
      const int c = strcmp(rows[j - 1].solver, rows[j].solver);
      if (c < 0 || (c == 0 && rows[j - 1].run < rows[j].run)) break;
      const run_row t = rows[j];
      rows[j] = rows[j - 1];
      rows[j - 1] = t;
    }
  return n;
}

/* Runs text on model (bound as "ld") with threads, into path; the status. */
static int run_experiment(const char* text, lbc_model* model, int threads, const char* path) {
  lbc_experiment* e = NULL;
  int status;
  remove(path);
  CHECK_OK(lbc_experiment_open_text(&e, text, "host.toml"));
  if (!e) return LBC_EINTERNAL;
  CHECK_OK(lbc_experiment_bind_model(e, "ld", model));
  CHECK_OK(lbc_experiment_set_threads(e, threads));
  CHECK_OK(lbc_experiment_set_output(e, path));
  status = lbc_experiment_run(e, NULL, NULL);
  lbc_experiment_free(e);
  return status;
}

static void test_experiment_threads(int clone) {
  light_dark_payload payload;
  run_row one[16], two[16];
  char path1[64], path2[64];
  light_dark_payload_init(&payload);
  lbc_model* host = make_light_dark(&payload, 1, clone);
  if (!host) return;
  snprintf(path1, sizeof path1, "callback_test_%d_t1.jsonl", clone);
  snprintf(path2, sizeof path2, "callback_test_%d_t2.jsonl", clone);
  CHECK_OK(run_experiment(kExperiment, host, 1, path1));
  CHECK_OK(run_experiment(kExperiment, host, 2, path2));
  const int n1 = read_runs(path1, one, 16);
  const int n2 = read_runs(path2, two, 16);
  CHECK(n1 == 8 && n2 == 8);
  for (int i = 0; i < n1 && i < n2; ++i) {
    CHECK(strcmp(one[i].solver, two[i].solver) == 0 && one[i].run == two[i].run);
    CHECK(same_double(one[i].discounted, two[i].discounted) && one[i].steps == two[i].steps);
    CHECK(!one[i].failed && !two[i].failed);
  }
  printf("experiment (payload_clone %d): %d runs equal at 1 and 2 threads (run 0: %g)\n", clone,
         n1, n1 > 0 ? one[0].discounted : NAN);
  lbc_model_free(host);
  CHECK(payload.overlaps == 0);
  if (clone) CHECK(payload.clones > 0 && payload.clones == payload.frees);
  else CHECK(payload.clones == 0);
  remove(path1);
  remove(path2);
}

/* The same file on the native scenario gives the same runs as on the host model. */
static void test_experiment_native(void) {
  light_dark_payload payload;
  run_row host_rows[16], native_rows[16];
  char native_text[1024];
  lbc_experiment* e = NULL;
  light_dark_payload_init(&payload);
  lbc_model* host = make_light_dark(&payload, 1, 1);
  if (!host) return;
  CHECK_OK(run_experiment(kExperiment, host, 2, "callback_test_host.jsonl"));
  snprintf(native_text, sizeof native_text, "[model]\nscenario = \"light_dark_1d\"\n%s",
           strstr(kExperiment, "[[solver]]"));
  CHECK_OK(lbc_experiment_open_text(&e, native_text, "native.toml"));
  CHECK_OK(lbc_experiment_set_output(e, "callback_test_native.jsonl"));
  CHECK_OK(lbc_experiment_run(e, NULL, NULL));
  lbc_experiment_free(e);
  const int n = read_runs("callback_test_host.jsonl", host_rows, 16);
  CHECK(n == 8 && read_runs("callback_test_native.jsonl", native_rows, 16) == n);
  for (int i = 0; i < n; ++i)
    CHECK(same_double(host_rows[i].discounted, native_rows[i].discounted) &&
          host_rows[i].steps == native_rows[i].steps);
  lbc_model_free(host);
  remove("callback_test_host.jsonl");
  remove("callback_test_native.jsonl");
}

/* lbc_experiment_open_results summarises a host model's result file with no
   model bound (docs/cluster.md "Merging"): it only reads the records. */
static void test_open_results_without_model(void) {
  light_dark_payload payload;
  run_row rows[16];
  lbc_experiment* e = NULL;
  lbc_result_row row;
  size_t count = 0;
  char summary[4096];
  const char* path = "callback_test_open.jsonl";
  light_dark_payload_init(&payload);
  lbc_model* host = make_light_dark(&payload, 1, 1);
  if (!host) return;
  CHECK_OK(run_experiment(kExperiment, host, 1, path));
  lbc_model_free(host);
  const int n = read_runs(path, rows, 16);
  CHECK(n == 8);
  CHECK_OK(lbc_experiment_open_results(&e, &path, 1));
  if (!e) return;
  CHECK_OK(lbc_experiment_result_count(e, &count));
  CHECK(count == 2);
  for (size_t i = 0; i < count && i < 2; ++i) {
    double sum = 0.0;
    int k = 0;
    CHECK_OK(lbc_result_row_init(&row, sizeof row));
    CHECK_OK(lbc_experiment_result(e, i, &row));
    for (int j = 0; j < n; ++j)
      if (strcmp(rows[j].solver, row.solver) == 0) {
        sum += rows[j].discounted;
        ++k;
      }
    CHECK(row.runs == 4 && row.failed == 0 && k == 4 && fabs(row.mean - sum / 4) < 1e-12);
  }
  CHECK_OK(lbc_experiment_summary_json(e, summary, sizeof summary, NULL));
  CHECK(strstr(summary, "\"model\":\"ld\"") != NULL);
  CHECK_STATUS(lbc_experiment_run(e, NULL, NULL), LBC_EINVAL);
  lbc_experiment_free(e);
  remove(path);
}

/* An unknown host name is a configuration error that lists the bound names. */
static void test_unknown_host(void) {
  light_dark_payload payload;
  lbc_experiment* e = NULL;
  int n_errors = 0;
  light_dark_payload_init(&payload);
  lbc_model* host = make_light_dark(&payload, 1, 0);
  CHECK_OK(lbc_experiment_open_text(&e, "[model]\nhost = \"lightdark\"\n[[solver]]\nname = \"pomcp\"\n",
                                    "unknown.toml"));
  CHECK_STATUS(lbc_experiment_check(e, &n_errors), LBC_ECONFIG);
  CHECK_MESSAGE("unknown host model 'lightdark' (no host model is bound");
  CHECK_OK(lbc_experiment_bind_model(e, "ld", host));
  CHECK_OK(lbc_experiment_bind_model(e, "other", host));
  CHECK_STATUS(lbc_experiment_check(e, &n_errors), LBC_ECONFIG);
  CHECK(n_errors == 1);
  CHECK_MESSAGE("unknown.toml:2:8: error: unknown host model 'lightdark' (bound host models: "
                "ld, other)");
  CHECK_OK(lbc_experiment_set(e, "model.host=ld"));
  CHECK_OK(lbc_experiment_check(e, &n_errors));
  {
    char config[4096];
    CHECK_OK(lbc_experiment_effective_config(e, config, sizeof config, NULL));
    CHECK(strstr(config, "[model]\nhost = \"ld\"\n") != NULL);
    CHECK(strstr(config, "[model.params]") == NULL);
  }
  lbc_experiment_free(e);
  /* A host model has no parameters. */
  CHECK_OK(lbc_experiment_open_text(
      &e, "[model]\nhost = \"ld\"\n[model.params]\nx = 1\n[[solver]]\nname = \"pomcp\"\n",
      "params.toml"));
  CHECK_OK(lbc_experiment_bind_model(e, "ld", host));
  CHECK_STATUS(lbc_experiment_check(e, &n_errors), LBC_ECONFIG);
  CHECK_MESSAGE("params.toml:2:1: error: [model] with host = \"...\" takes no other key");
  lbc_experiment_free(e);
  lbc_model_free(host);
}

/* ---- the table's validation ------------------------------------------------ */

static void test_bad_tables(void) {
  light_dark_payload payload;
  lbc_model_callbacks cb;
  lbc_model* m = NULL;
  light_dark_payload_init(&payload);

  CHECK_STATUS(lbc_model_create_callbacks(&m, NULL, &payload), LBC_EINVAL);
  CHECK_STATUS(lbc_model_callbacks_init(&cb, sizeof cb - 1), LBC_EINVAL);

  memset(&cb, 0, sizeof cb);
  light_dark_callbacks(&cb, 1, 0);
  CHECK_STATUS(lbc_model_create_callbacks(&m, &cb, &payload), LBC_EINVAL);
  CHECK_MESSAGE("lbc_model_callbacks struct_size 0 is smaller than its first version");
  cb.struct_size = (uint32_t)sizeof cb + 8;
  CHECK_STATUS(lbc_model_create_callbacks(&m, &cb, &payload), LBC_EINVAL);
  CHECK_MESSAGE("is newer than this library (");

#define EXPECT_BAD_TABLE(change, text)                                  \
  do {                                                                  \
    CHECK_OK(lbc_model_callbacks_init(&cb, sizeof cb));                 \
    light_dark_callbacks(&cb, 1, 0);                                    \
    change;                                                             \
    CHECK_STATUS(lbc_model_create_callbacks(&m, &cb, &payload), LBC_EINVAL); \
    CHECK(m == NULL);                                                   \
    CHECK_MESSAGE(text);                                                \
  } while (0)

  EXPECT_BAD_TABLE(cb.state_dim = 0, "lbc_model_create_callbacks: state_dim must be > 0, not 0");
  EXPECT_BAD_TABLE(cb.obs_dim = -1, "obs_dim must be > 0, not -1");
  EXPECT_BAD_TABLE(cb.num_actions = 0, "num_actions must be > 0, not 0");
  EXPECT_BAD_TABLE(cb.discount = 0.0, "discount must be in (0, 1], not 0");
  EXPECT_BAD_TABLE(cb.discount = 1.5, "discount must be in (0, 1], not 1.5");
  EXPECT_BAD_TABLE(cb.max_steps = 0, "max_steps must be > 0, not 0");
  EXPECT_BAD_TABLE(cb.step = NULL, "the required callback step is NULL");
  EXPECT_BAD_TABLE(cb.sample_initial_state = NULL,
                   "the required callback sample_initial_state is NULL");
  EXPECT_BAD_TABLE(cb.obs_log_density = NULL, "the required callback obs_log_density is NULL");
  EXPECT_BAD_TABLE(cb.name = NULL, "name is NULL or empty");
  EXPECT_BAD_TABLE(cb.particle_lower_bound_action = 5,
                   "particle_lower_bound_action 5 is out of range 0..4");
  EXPECT_BAD_TABLE(cb.reward_min = 200.0,
                   "reward_min and reward_max must be finite with reward_min <= reward_max");
  EXPECT_BAD_TABLE(light_dark_callbacks(&cb, 1, 1); cb.payload_free = NULL,
                   "payload_clone is set but payload_free is NULL");
#undef EXPECT_BAD_TABLE

  /* Defaults: action names a0.., no heuristic, DESPOT refused without bounds. */
  {
    lbc_model_info info;
    lbc_planner* p = NULL;
    char name[16];
    CHECK_OK(lbc_model_callbacks_init(&cb, sizeof cb));
    light_dark_callbacks(&cb, 1, 0);
    cb.action_names = NULL;
    cb.heuristic = NULL;
    cb.despot_upper_bound = NULL;
    cb.has_reward_bounds = 0;
    CHECK_OK(lbc_model_create_callbacks(&m, &cb, &payload));
    CHECK_OK(lbc_model_action_name(m, 3, name, sizeof name, NULL));
    CHECK(strcmp(name, "a3") == 0);
    CHECK_OK(lbc_model_name(m, name, sizeof name, NULL));
    CHECK(strcmp(name, "light_dark_c") == 0);
    CHECK_OK(lbc_model_info_init(&info, sizeof info));
    CHECK_OK(lbc_model_get_info(m, &info));
    CHECK(info.state_dim == 1 && info.num_actions == 5 && info.discount == 0.95 &&
          info.max_steps == 100 && info.has_heuristic == 0);
    CHECK_STATUS(lbc_planner_create(&p, m, "despot", NULL, 1), LBC_EUNSUPPORTED);
    CHECK_MESSAGE("upper bound");
    CHECK_OK(lbc_planner_create(&p, m, "pomcp", NULL, 1)); /* random rollouts */
    lbc_planner_free(p);
    lbc_model_free(m);
  }
}

/* ---- failing callbacks -------------------------------------------------------- */

/* A light-dark model whose callbacks fail on demand. */
typedef struct faulty {
  light_dark_payload ld;
  int step_fails;          /* step returns 3 with a message */
  int nan_density;         /* obs_log_density gives NaN */
  int too_many_consistent; /* sample_consistent_states claims n + 1 (1) or writes it (2) */
  double initial_failure;  /* sample_initial_state fails with this probability */
} faulty;

static lbc_model_callbacks light_dark_table;

static int faulty_initial_state(void* payload, lbc_rng* rng, double* state) {
  faulty* f = (faulty*)payload;
  double u = 1.0;
  if (f->initial_failure > 0.0) {
    lbc_rng_uniform(rng, &u);
    if (u < f->initial_failure) {
      lbc_callback_set_error("unlucky draw");
      return 5;
    }
  }
  return light_dark_table.sample_initial_state(payload, rng, state);
}

static int faulty_step(void* payload, const double* state, int action, lbc_rng* rng,
                       double* next_state, double* obs, double* reward, int* terminal) {
  if (((faulty*)payload)->step_fails) {
    lbc_callback_set_error("the simulator lost its connection");
    return 3;
  }
  return light_dark_table.step(payload, state, action, rng, next_state, obs, reward, terminal);
}

/* Observations above 1000 are impossible everywhere, which depletes a belief. */
static int faulty_density(void* payload, const double* next_state, int action, const double* obs,
                          double* out) {
  if (((faulty*)payload)->nan_density) {
    *out = NAN;
    return 0;
  }
  if (obs[0] > 1000.0) {
    *out = -INFINITY;
    return 0;
  }
  return light_dark_table.obs_log_density(payload, next_state, action, obs, out);
}

static int faulty_consistent(void* payload, int action, const double* obs, size_t n, lbc_rng* rng,
                             double* states, size_t* written) {
  (void)action;
  (void)obs;
  (void)rng;
  const int mode = ((faulty*)payload)->too_many_consistent;
  if (!mode) return 0;
  for (size_t i = 0; i < n; ++i) states[i] = 0.0;
  if (mode == 2) {
    states[n] = 0.0; /* one row more than asked for, but claims n */
    *written = n;
    return 0;
  }
  *written = n + 1;
  return 0;
}

static lbc_model* make_faulty(faulty* f) {
  lbc_model_callbacks cb;
  lbc_model* m = NULL;
  light_dark_payload_init(&f->ld);
  CHECK_OK(lbc_model_callbacks_init(&cb, sizeof cb));
  light_dark_callbacks(&cb, 0, 0);
  light_dark_table = cb;
  cb.name = "faulty";
  cb.sample_initial_state = faulty_initial_state;
  cb.step = faulty_step;
  cb.obs_log_density = faulty_density;
  cb.obs_log_density_batch = NULL;
  cb.sample_consistent_states = faulty_consistent;
  CHECK_OK(lbc_model_create_callbacks(&m, &cb, f));
  return m;
}

static void test_failing_callbacks(void) {
  faulty f;
  lbc_planner* p = NULL;
  lbc_budget budget;
  int action = -1;
  memset(&f, 0, sizeof f);
  lbc_model* m = make_faulty(&f);
  if (!m) return;
  CHECK_OK(lbc_budget_init(&budget, sizeof budget));
  budget.episodes = 50;
  CHECK_OK(lbc_planner_create(&p, m, "pomcpow", NULL, 3));
  CHECK_OK(lbc_planner_reset(p, 100));

  f.step_fails = 1;
  CHECK_STATUS(lbc_planner_plan(p, &budget, &action), LBC_EMODEL);
  CHECK_MESSAGE("host model 'faulty': callback step returned 3: the simulator lost its "
                "connection");
  f.step_fails = 0;
  CHECK_OK(lbc_planner_plan(p, &budget, &action)); /* the planner carries on */

  f.nan_density = 1;
  {
    const double obs = 1.0;
    CHECK_STATUS(lbc_planner_update(p, 1, &obs, 1), LBC_EMODEL);
    CHECK_MESSAGE("host model 'faulty': callback obs_log_density gave log-density NaN");
  }
  f.nan_density = 0;

  f.too_many_consistent = 1;
  CHECK_OK(lbc_planner_reset(p, 100));
  {
    const double impossible = 5000.0;
    CHECK_STATUS(lbc_planner_update(p, 1, &impossible, 1), LBC_EMODEL);
    CHECK_MESSAGE("host model 'faulty': callback sample_consistent_states wrote");
    CHECK_MESSAGE("more than the");
  }
  f.too_many_consistent = 2;
  CHECK_OK(lbc_planner_reset(p, 100));
  {
    const double impossible = 5000.0;
    CHECK_STATUS(lbc_planner_update(p, 1, &impossible, 1), LBC_EMODEL);
    CHECK_MESSAGE(
        "host model 'faulty': callback sample_consistent_states wrote past its buffer, "
        "more than the 100 asked for");
  }
  f.too_many_consistent = 0;

  /* A message is taken once: a later failure without one has none. */
  f.step_fails = 1;
  CHECK_STATUS(lbc_planner_plan(p, &budget, &action), LBC_EMODEL);
  lbc_planner_free(p);
  lbc_model_free(m);
}

/* In an experiment the runs whose callbacks fail fail alone: the others
   finish, at 1 and at 2 threads alike. */
static void test_failing_runs(void) {
  faulty f;
  run_row rows[2][16];
  int n[2];
  memset(&f, 0, sizeof f);
  f.initial_failure = 0.004;
  lbc_model* m = make_faulty(&f);
  if (!m) return;
  for (int k = 0; k < 2; ++k) {
    char path[64];
    snprintf(path, sizeof path, "callback_test_fail_%d.jsonl", k);
    CHECK_STATUS(run_experiment(kExperiment, m, k + 1, path), LBC_ERUNFAILED);
    CHECK_MESSAGE("run(s) failed; first: ");
    CHECK_MESSAGE("host model 'faulty': callback sample_initial_state returned 5: unlucky draw");
    n[k] = read_runs(path, rows[k], 16);
    remove(path);
  }
  int failed = 0;
  CHECK(n[0] == 8 && n[1] == 8);
  for (int i = 0; i < n[0] && i < n[1]; ++i) {
    failed += rows[0][i].failed;
    CHECK(rows[0][i].failed == rows[1][i].failed && rows[0][i].steps == rows[1][i].steps);
    if (!rows[0][i].failed) CHECK(same_double(rows[0][i].discounted, rows[1][i].discounted));
  }
  CHECK(failed > 0 && failed < n[0]);
  printf("failing runs: %d of %d failed, the others finished\n", failed, n[0]);
  lbc_model_free(m);
}

int main(void) {
  test_identity_with_native();
  test_experiment_threads(0);
  test_experiment_threads(1);
  test_experiment_native();
  test_open_results_without_model();
  test_unknown_host();
  test_bad_tables();
  test_failing_callbacks();
  test_failing_runs();
  if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
  return failures ? EXIT_FAILURE : EXIT_SUCCESS;
}
