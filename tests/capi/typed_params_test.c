/* The typed registry and typed parameters: the LABECOP solver's parameters
   with their defaults, as the same tables as lbc_registry_json give them, and
   parameters set through lbc_params giving the same planner, the same checks
   and the same messages as TOML text. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

static lbc_param_info param_of(int kind, const char* entry, size_t index) {
  size_t at = 0;
  lbc_param_info p;
  lbc_param_info_init(&p, sizeof p);
  CHECK_OK(lbc_registry_find(kind, entry, &at));
  CHECK_OK(lbc_registry_get_param(kind, at, index, &p));
  return p;
}

static void test_labecop_parameters(void) {
  size_t n = 0, at = 99;
  CHECK_OK(lbc_registry_count(LBC_REGISTRY_SOLVERS, &n));
  CHECK(n == 5);
  CHECK_OK(lbc_registry_find(LBC_REGISTRY_SOLVERS, "labecop", &at));
  CHECK(at == 0);
  lbc_registry_entry e;
  CHECK_OK(lbc_registry_entry_init(&e, sizeof e));
  CHECK_OK(lbc_registry_get_entry(LBC_REGISTRY_SOLVERS, at, &e));
  CHECK(strcmp(e.name, "labecop") == 0 && strncmp(e.doc, "LABECOP: ", 9) == 0);

  static const char* names[] = {"c",
                                "max_depth",
                                "backup",
                                "count_ended_in_nplus",
                                "final_action",
                                "trunc",
                                "max_extracted",
                                "belief_leaf",
                                "c_rel",
                                "merge_histories",
                                "reuse_episodes",
                                "min_reuse_ess",
                                "max_reused_episodes"};
  static const int types[] = {
      LBC_PARAM_REAL,    LBC_PARAM_INTEGER, LBC_PARAM_STRING,  LBC_PARAM_BOOLEAN, LBC_PARAM_STRING,
      LBC_PARAM_REAL,    LBC_PARAM_INTEGER, LBC_PARAM_BOOLEAN, LBC_PARAM_REAL,    LBC_PARAM_BOOLEAN,
      LBC_PARAM_BOOLEAN, LBC_PARAM_REAL,    LBC_PARAM_INTEGER};
  static const char* defaults[] = {
      "-1.0", "0",    "\"bellman_max\"", "true", "\"max_q\"", "inf", "0", "true",
      "0.5",  "true", "false",           "10.0", "-1"};
  CHECK(e.num_params == 13);
  for (size_t i = 0; i < 13 && i < e.num_params; ++i) {
    const lbc_param_info p = param_of(LBC_REGISTRY_SOLVERS, "labecop", i);
    printf("  %-22s type %d default %s\n", p.name, p.type, p.default_text);
    CHECK(strcmp(p.name, names[i]) == 0);
    CHECK(p.type == types[i]);
    CHECK(strcmp(p.default_text, defaults[i]) == 0);
    CHECK(p.doc[0] != '\0');
  }
  lbc_param_info p = param_of(LBC_REGISTRY_SOLVERS, "labecop", 0); /* c */
  CHECK(p.default_real == -1.0 && p.min == -1.0 && p.max == INFINITY && p.choices == NULL);
  p = param_of(LBC_REGISTRY_SOLVERS, "labecop", 1); /* max_depth: unbounded above */
  CHECK(p.default_integer == 0 && p.min == 0.0 && p.max == INFINITY);
  p = param_of(LBC_REGISTRY_SOLVERS, "labecop", 2); /* backup */
  CHECK(strcmp(p.default_string, "bellman_max") == 0 && p.num_choices == 2);
  CHECK(p.num_choices == 2 && strcmp(p.choices[1], "monte_carlo") == 0);
  CHECK(p.min == -INFINITY && p.max == INFINITY);
  p = param_of(LBC_REGISTRY_SOLVERS, "labecop", 3);
  CHECK(p.default_boolean == 1 && p.default_string == NULL);
  p = param_of(LBC_REGISTRY_SOLVERS, "labecop", 5); /* trunc */
  CHECK(p.default_real == INFINITY);
  p = param_of(LBC_REGISTRY_SOLVERS, "pomcp", 4); /* discretisation.width */
  CHECK(strcmp(p.name, "discretisation.width") == 0 && p.type == LBC_PARAM_REAL_LIST);
  CHECK(p.default_list_len == 1 && p.default_list[0] == 1.0 && p.min == 1e-300);
  CHECK(strcmp(p.default_text, "[1.0]") == 0);
  p = param_of(LBC_REGISTRY_SCENARIOS, "light_dark_1d", 0);
  CHECK(strcmp(p.name, "light") == 0 && p.default_real == 10.0 && p.min == -INFINITY);
}

/* Every scenario, solver and parameter of the typed query is in
   lbc_registry_json too: each carries one "doc" there. */
static void test_same_tables_as_json(void) {
  size_t docs = 0;
  for (int kind = LBC_REGISTRY_SCENARIOS; kind <= LBC_REGISTRY_SCRIPT_MODELS; ++kind) {
    size_t n = 0;
    CHECK_OK(lbc_registry_count(kind, &n));
    for (size_t i = 0; i < n; ++i) {
      lbc_registry_entry e;
      lbc_registry_entry_init(&e, sizeof e);
      CHECK_OK(lbc_registry_get_entry(kind, i, &e));
      docs += e.num_params + (kind == LBC_REGISTRY_SCRIPT_MODELS ? 0 : 1);
    }
  }
  size_t needed = 0;
  lbc_registry_json(NULL, 0, &needed);
  char* json = malloc(needed);
  CHECK_OK(lbc_registry_json(json, needed, NULL));
  size_t json_docs = 0;
  for (const char* at = json; (at = strstr(at, "\"doc\":")) != NULL; ++at) ++json_docs;
  CHECK(docs == json_docs);
  free(json);

#ifdef LABECOP_WITH_LUA
  const lbc_param_info p = param_of(LBC_REGISTRY_SCRIPT_MODELS, "script", 0);
  CHECK(strcmp(p.name, "memory_limit_mb") == 0 && p.default_integer == 256);
  CHECK(p.min == 1.0 && p.max == 1048576.0);
#endif
}

static void test_registry_errors(void) {
  size_t n = 0;
  lbc_param_info p;
  lbc_param_info_init(&p, sizeof p);
  CHECK_FAILS_WITH(lbc_registry_count(7, &n), LBC_EINVAL,
                   "lbc_registry_count: kind 7 is none of LBC_REGISTRY_SCENARIOS (0), "
                   "LBC_REGISTRY_SOLVERS (1), LBC_REGISTRY_SCRIPT_MODELS (2)");
  CHECK_FAILS_WITH(lbc_registry_find(LBC_REGISTRY_SOLVERS, "labecopp", &n), LBC_ENOTFOUND,
                   "unknown solver 'labecopp'; did you mean 'labecop'? (valid solvers: labecop, "
                   "pomcpow, pomcp, abt, despot)");
  CHECK_FAILS_WITH(lbc_registry_get_param(LBC_REGISTRY_SOLVERS, 0, 13, &p), LBC_EINVAL,
                   "lbc_registry_get_param: parameter index 13 >= the 13 parameters of 'labecop'");
  CHECK_FAILS_WITH(lbc_registry_get_param(LBC_REGISTRY_SOLVERS, 5, 0, &p), LBC_EINVAL,
                   "lbc_registry_get_param: entry index 5 >= 5 entries of kind 1");
}

enum { kSteps = 5 };

/* Plans kSteps steps of a LightDark1D run at a fixed episode budget. */
static void play(lbc_planner* p, const lbc_model* m, int actions[kSteps], double q0[5]) {
  lbc_rng* world = NULL;
  CHECK_OK(lbc_rng_create(&world, 5));
  CHECK_OK(lbc_planner_reset(p, 300));
  lbc_budget b;
  lbc_budget_init(&b, sizeof b);
  b.episodes = 300;
  double state[1], next[1], obs[1];
  lbc_model_sample_initial_state(m, world, state, 1);
  for (int t = 0; t < kSteps; ++t) {
    CHECK_OK(lbc_planner_plan(p, &b, &actions[t]));
    if (t == 0) {
      lbc_plan_stats s;
      lbc_plan_stats_init(&s, sizeof s);
      CHECK_OK(lbc_planner_get_stats(p, &s, q0, NULL, 5));
    }
    int terminal = 0;
    CHECK_OK(lbc_model_step(m, state, 1, actions[t], world, next, 1, obs, 1, NULL, &terminal));
    if (terminal) break;
    CHECK_OK(lbc_planner_update(p, actions[t], obs, 1));
    state[0] = next[0];
  }
  lbc_rng_free(world);
}

static void test_typed_equals_toml(void) {
  lbc_params* model_params = NULL;
  CHECK_OK(lbc_params_create(&model_params));
  CHECK_OK(lbc_params_set_int(model_params, "max_steps", 40));
  lbc_model* typed_model = NULL;
  lbc_model* toml_model = NULL;
  CHECK_OK(lbc_model_create_params(&typed_model, "light_dark_1d", model_params));
  CHECK_OK(lbc_model_create(&toml_model, "light_dark_1d", "max_steps = 40"));
  lbc_model_info info;
  lbc_model_info_init(&info, sizeof info);
  CHECK_OK(lbc_model_get_info(typed_model, &info));
  CHECK(info.max_steps == 40);
  lbc_params_free(model_params);

  lbc_params* params = NULL;
  CHECK_OK(lbc_params_create(&params));
  CHECK_OK(lbc_params_set_real(params, "c", 7.0)); /* replaced below */
  CHECK_OK(lbc_params_set_real(params, "c", 20.0));
  lbc_planner* typed = NULL;
  lbc_planner* toml = NULL;
  lbc_planner* by_default = NULL;
  CHECK_OK(lbc_planner_create_params(&typed, typed_model, "labecop", params, 11));
  CHECK_OK(lbc_planner_create(&toml, toml_model, "labecop", "c = 20.0", 11));
  CHECK_OK(lbc_planner_create_params(&by_default, toml_model, "labecop", NULL, 11));
  int a_typed[kSteps] = {0}, a_toml[kSteps] = {0}, a_default[kSteps] = {0};
  double q_typed[5], q_toml[5], q_default[5];
  play(typed, typed_model, a_typed, q_typed);
  play(toml, toml_model, a_toml, q_toml);
  play(by_default, toml_model, a_default, q_default);
  CHECK(memcmp(a_typed, a_toml, sizeof a_typed) == 0);
  CHECK(memcmp(q_typed, q_toml, sizeof q_typed) == 0);
  /* c matters: the default c = 1 searches differently. */
  CHECK(memcmp(q_typed, q_default, sizeof q_typed) != 0);
  lbc_planner_free(typed);
  lbc_planner_free(toml);
  lbc_planner_free(by_default);
  lbc_params_free(params);
  lbc_model_free(typed_model);
  lbc_model_free(toml_model);
}

static char toml_reason[512];

/* The part of a message after "<where>: error: ". */
static const char* reason_of(const char* message) {
  const char* at = strstr(message, ": error: ");
  return at ? at + 9 : message;
}

/* A bad typed value fails as the TOML text does, with the same reason, citing
   the setter where the text cites a line. Frees params. */
static void check_like_toml(lbc_params* params, const char* toml, const char* origin) {
  lbc_model* m = NULL;
  lbc_planner* p = NULL;
  CHECK_OK(lbc_model_create(&m, "light_dark_1d", NULL));
  CHECK(lbc_planner_create(&p, m, "pomcp", toml, 1) == LBC_ECONFIG);
  snprintf(toml_reason, sizeof toml_reason, "%s", reason_of(lbc_last_error()->message));
  CHECK(lbc_planner_create_params(&p, m, "pomcp", params, 1) == LBC_ECONFIG);
  const lbc_error* e = lbc_last_error();
  CHECK(p == NULL);
  CHECK(strncmp(e->message, origin, strlen(origin)) == 0);
  CHECK(e->file != NULL && strcmp(e->file, origin) == 0 && e->line == 0);
  if (strcmp(reason_of(e->message), toml_reason) != 0) {
    fprintf(stderr, "typed: %s\ntoml:  %s\n", e->message, toml_reason);
    ++failures;
  }
  lbc_model_free(m);
  lbc_params_free(params);
}

static lbc_params* new_params(void) {
  lbc_params* p = NULL;
  CHECK_OK(lbc_params_create(&p));
  return p;
}

static void test_typed_errors_like_toml(void) {
  lbc_params* p = new_params();
  lbc_params_set_real(p, "c", -2.0);
  check_like_toml(p, "c = -2.0", "lbc_params_set_real c");
  CHECK(strcmp(toml_reason, "'c' = -2.0 is outside [-1, inf] in params of solver pomcp") == 0);

  p = new_params();
  lbc_params_set_real(p, "cc", 1.0);
  check_like_toml(p, "cc = 1.0", "lbc_params_set_real cc");
  CHECK(strstr(toml_reason, "did you mean 'c'?") != NULL);

  p = new_params();
  lbc_params_set_string(p, "c", "x");
  check_like_toml(p, "c = \"x\"", "lbc_params_set_string c");

  p = new_params();
  lbc_params_set_real(p, "max_depth", 2.5);
  check_like_toml(p, "max_depth = 2.5", "lbc_params_set_real max_depth");

  p = new_params();
  lbc_params_set_string(p, "discretisation.kind", "cells");
  check_like_toml(p, "discretisation = { kind = \"cells\" }",
                  "lbc_params_set_string discretisation.kind");

  p = new_params();
  const double zero_width[1] = {0.0};
  lbc_params_set_real_list(p, "discretisation.width", zero_width, 1);
  check_like_toml(p, "discretisation = { width = [0.0] }",
                  "lbc_params_set_real_list discretisation.width");

  /* Nested parameters by their dotted names, an integer where a real goes,
     and the misuse of the setters themselves. */
  p = new_params();
  CHECK_OK(lbc_params_set_string(p, "discretisation.kind", "distance"));
  CHECK_OK(lbc_params_set_int(p, "discretisation.threshold", 1));
  CHECK_OK(lbc_params_set_bool(p, "reuse_tree", 1));
  lbc_model* m = NULL;
  lbc_planner* planner = NULL;
  CHECK_OK(lbc_model_create(&m, "light_dark_1d", NULL));
  CHECK_OK(lbc_planner_create_params(&planner, m, "pomcp", p, 1));
  lbc_planner_free(planner);
  CHECK_FAILS_WITH(lbc_params_set_real(p, "", 1.0), LBC_EINVAL,
                   "lbc_params_set_real: name is empty");
  CHECK_FAILS_WITH(lbc_params_set_string(p, "x", NULL), LBC_EINVAL,
                   "lbc_params_set_string: value is NULL");
  CHECK_FAILS_WITH(lbc_params_set_int(NULL, "x", 1), LBC_EINVAL,
                   "lbc_params_set_int: params or name is NULL");
  CHECK_FAILS_WITH(lbc_planner_create_params(&planner, m, "pomcpp", p, 1), LBC_ENOTFOUND,
                   "unknown solver 'pomcpp'; did you mean 'pomcp'? (valid solvers: labecop, "
                   "pomcpow, pomcp, abt, despot)");
  CHECK(planner == NULL);
  lbc_params_free(p);
  lbc_params_free(NULL);
  lbc_model_free(m);

  p = new_params();
  lbc_params_set_real(p, "light", NAN);
  CHECK(lbc_model_create_params(&m, "light_dark_1d", p) == LBC_ECONFIG);
  CHECK(strcmp(lbc_last_error()->message,
               "lbc_params_set_real light: error: 'light' is NaN in params of scenario "
               "light_dark_1d") == 0);
  CHECK(m == NULL);
  lbc_params_free(p);
}

static void test_script_params(void) {
  lbc_params* params = new_params();
  lbc_params* options = new_params();
  CHECK_OK(lbc_params_set_int(params, "max_steps", 12));
  CHECK_OK(lbc_params_set_int(options, "memory_limit_mb", 64));
  lbc_model* m = NULL;
  const char* script = LABECOP_SOURCE_DIR "/lua/examples/light_dark_1d.lua";
#ifdef LABECOP_WITH_LUA
  CHECK_OK(lbc_model_create_script_params(&m, script, params, options));
  lbc_model_info info;
  lbc_model_info_init(&info, sizeof info);
  CHECK_OK(lbc_model_get_info(m, &info));
  CHECK(info.max_steps == 12);
  lbc_model_free(m);
  m = NULL;
  CHECK_OK(lbc_params_set_int(options, "memory_limit_mb", 0));
  CHECK(lbc_model_create_script_params(&m, script, params, options) == LBC_ECONFIG);
  CHECK(strncmp(lbc_last_error()->message,
                "lbc_params_set_int memory_limit_mb: error: 'memory_limit_mb' = 0 is outside "
                "[1, 1048576] in options of ",
                95) == 0);
#else
  CHECK(lbc_model_create_script_params(&m, script, params, options) == LBC_EUNSUPPORTED);
#endif
  CHECK(m == NULL);
  lbc_params_free(params);
  lbc_params_free(options);
}

int main(void) {
  test_labecop_parameters();
  test_same_tables_as_json();
  test_registry_errors();
  test_typed_equals_toml();
  test_typed_errors_like_toml();
  test_script_params();
  if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
  return failures ? 1 : 0;
}
