/* labecop.h: the stable C ABI of labecop, online POMDP planning for problems
   with continuous observations (LABECOP and the POMCPOW, POMCP, ABT and
   DESPOT baselines).

   Conventions (see docs/c-api.md for the concepts and a complete example):
   - Every object is an opaque handle made by lbc_<object>_create/open and
     released by lbc_<object>_free, which accepts NULL.
   - Calls that can fail return an int status: LBC_OK (0) or a negative
     LBC_E* code. The message, and the file, line and column where one
     applies, are in lbc_last_error(), which is per thread and meaningful
     right after a failed call.
   - Text and arrays come out through caller buffers with a capacity. When a
     buffer is too small the call returns LBC_EBUFSIZE and stores the size it
     needs in *needed (bytes including the terminating NUL for text), so the
     caller can retry; buffers may be NULL when their capacity is 0.
   - Structs that cross the boundary start with uint32_t struct_size; fill
     them with their lbc_<struct>_init(&s, sizeof s) function first, so that
     the library knows which fields the caller's version of the struct has.
     Structs only grow at the end. The library accepts every size an earlier
     header produced (from the struct's first version up to its own) and
     reads or writes only the fields inside struct_size; fields a caller's
     older struct lacks take their defaults. A size larger than the library's
     struct (a newer header) or smaller than the first version is refused
     with LBC_EINVAL, by the init function and by every call given the
     struct, and nothing is written (docs/c-api.md, "Struct versions").
     A struct the library hands to a callback (lbc_progress) carries the
     library's size: read a field only if it lies inside struct_size.
   - Parameters are TOML text ("c = 20.0\ndiscretisation = { kind = \"grid\" }")
     or a typed lbc_params set, checked against the parameter tables that
     lbc_registry_json and lbc_registry_get_param list.
   - No C++ exception or Lua error ever crosses this boundary, and the library
     never prints: it reports through status codes and lbc_set_log_handler.

   Each declaration carries the tags Ownership:, Nullable:, Thread-safety: and
   Errors: where they apply. Anything not declared here is not API. */
#ifndef LABECOP_H
#define LABECOP_H

#include <stddef.h>
#include <stdint.h>

#include "labecop/labecop_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- version ----------------------------------------------------------- */

#define LBC_VERSION_MAJOR 0
#define LBC_VERSION_MINOR 1
#define LBC_VERSION_PATCH 0
#define LBC_VERSION_STRING "0.1.0"
/* MAJOR * 10000 + MINOR * 100 + PATCH; compare with lbc_version_number(). */
#define LBC_VERSION_NUMBER (LBC_VERSION_MAJOR * 10000 + LBC_VERSION_MINOR * 100 + LBC_VERSION_PATCH)
/* True when the header is at least version maj.min.patch. */
#define LBC_VERSION_CHECK(maj, min, patch) \
  (LBC_VERSION_NUMBER >= ((maj) * 10000 + (min) * 100 + (patch)))
/* The ABI number; it sets the soname (liblabecop.so.<abi>). */
#define LBC_ABI_VERSION 1

/* The library's version as LBC_VERSION_NUMBER computes it.
   Thread-safety: safe. */
LBC_API int lbc_version_number(void);

/* The library's version, e.g. "0.1.0".
   Ownership: static storage; do not free. Thread-safety: safe. */
LBC_API const char* lbc_version_string(void);

/* The library's ABI number; equal to LBC_ABI_VERSION of a compatible header.
   Thread-safety: safe. */
LBC_API int lbc_abi_version(void);

/* Build provenance: version, git describe, build type and compiler.
   Ownership: static storage; do not free. Thread-safety: safe. */
LBC_API const char* lbc_build_info(void);

/* ---- status codes and errors -------------------------------------------- */

#define LBC_OK 0
#define LBC_EINTERNAL (-1)    /* an unexpected internal failure (a bug) */
#define LBC_EINVAL (-2)       /* a bad argument: NULL handle, wrong length, bad index */
#define LBC_ENOTFOUND (-3)    /* unknown scenario, solver, parameter, or a missing file */
#define LBC_ECONFIG (-4)      /* a malformed or ill-typed configuration */
#define LBC_ESCRIPT (-5)      /* a Lua script failed */
#define LBC_EUNSUPPORTED (-6) /* the model lacks what the solver needs, or the build lacks Lua */
#define LBC_EMODEL (-7)       /* the model returned NaN, a bad density, ... */
#define LBC_EIO (-8)          /* a file could not be read or written */
#define LBC_ECANCELLED (-9)   /* a callback (or lbc_experiment_cancel) asked to stop */
#define LBC_EBUFSIZE (-10)    /* a caller buffer is too small; *needed says how big */
#define LBC_ENOMEM (-11)      /* out of memory */
#define LBC_ERUNFAILED (-12)  /* an experiment finished, but some runs failed */

/* What went wrong in the last failed call on this thread. */
typedef struct lbc_error {
  int code;            /* an LBC_E* code; LBC_OK when no call has failed */
  const char* message; /* never NULL; several lines for configuration errors */
  const char* file;    /* the TOML or Lua file (or "--set ..."), or NULL */
  int line;            /* 1-based; 0 when unknown */
  int column;          /* 1-based; 0 when unknown */
} lbc_error;

/* The last failure on this thread.
   Ownership: owned by the library; valid until the next failing lbc_ call on
   this thread. Never NULL. Thread-safety: per thread. */
LBC_API const lbc_error* lbc_last_error(void);

/* Resets this thread's last error to LBC_OK with an empty message.
   Thread-safety: per thread. */
LBC_API void lbc_clear_error(void);

/* The name of a status code ("LBC_ECONFIG"), or "LBC_E?" for an unknown one.
   Ownership: static storage. Thread-safety: safe. */
LBC_API const char* lbc_status_name(int status);

/* ---- logging ------------------------------------------------------------- */

#define LBC_LOG_ERROR 0
#define LBC_LOG_WARNING 1
#define LBC_LOG_INFO 2
#define LBC_LOG_DEBUG 3

/* Receives the library's log messages (belief depletion, failed runs, ...).
   It may be called from any thread, also from experiment worker threads, so
   it must be thread-safe; it must not call back into the library. */
typedef void (*lbc_log_fn)(int level, const char* message, void* payload);

/* Installs a process-wide log handler; messages above max_level are dropped.
   Nullable: fn (NULL removes the handler; then nothing is logged), payload.
   Thread-safety: safe. */
LBC_API void lbc_set_log_handler(lbc_log_fn fn, void* payload, int max_level);

/* ---- registry ------------------------------------------------------------ */

/* Lists the native scenarios and the solvers as JSON:
   {"version":..., "abi":..., "scenarios":[{"name","doc","params":[...]}],
    "solvers":[...], "script_models":{"available":bool,"options":[...]}},
   each parameter as {"name","type","default","doc","min","max","choices"}
   (type one of real, integer, boolean, string, real_list; min/max null
   when unbounded).
   Nullable: buf when capacity is 0; needed.
   Errors: LBC_EBUFSIZE (then *needed holds the size with the NUL).
   Thread-safety: safe. */
LBC_API int lbc_registry_json(char* buf, size_t capacity, size_t* needed);

/* ---- random numbers -------------------------------------------------------- */

/* A seeded generator for lbc_model_step and lbc_model_sample_initial_state. */
typedef struct lbc_rng lbc_rng;

/* Ownership: *out is yours; release it with lbc_rng_free.
   Errors: LBC_EINVAL (out is NULL). */
LBC_API int lbc_rng_create(lbc_rng** out, uint64_t seed);

/* Nullable: rng. The generator a host model callback receives is not
   yours: freeing it does nothing. */
LBC_API void lbc_rng_free(lbc_rng* rng);

/* Restarts the generator's stream from seed. Errors: LBC_EINVAL.
   Thread-safety: one thread at a time per generator. */
LBC_API int lbc_rng_reseed(lbc_rng* rng, uint64_t seed);

/* A uniform draw in [0, 1). Errors: LBC_EINVAL. */
LBC_API int lbc_rng_uniform(lbc_rng* rng, double* out);

/* A standard normal draw (Box-Muller; every second call returns the cached
   spare value, as the library's own models draw). Errors: LBC_EINVAL. */
LBC_API int lbc_rng_normal(lbc_rng* rng, double* out);

/* The next 64 random bits of the stream. Errors: LBC_EINVAL. */
LBC_API int lbc_rng_uint64(lbc_rng* rng, uint64_t* out);

/* A uniform integer in [lo, hi], inclusive, unbiased (the draw the library's
   own models use for integers). Errors: LBC_EINVAL (NULL, lo > hi). */
LBC_API int lbc_rng_integer(lbc_rng* rng, int64_t lo, int64_t hi, int64_t* out);

/* The seed of sub-stream index of seed; the experiment runner seeds run i
   with lbc_derive_seed(seed, i). Thread-safety: safe. */
LBC_API uint64_t lbc_derive_seed(uint64_t seed, uint64_t index);

/* ---- models ------------------------------------------------------------------ */

/* A model configuration (a scenario with its parameters, or a script).
   Thread-safety: a model may be shared by threads; its calls are serialised
   internally, and planners made from it use their own model instances. */
typedef struct lbc_model lbc_model;

/* Creates a native scenario's model.
   toml_params: the scenario's parameters as TOML text ("light = 8.0").
   Nullable: toml_params (NULL or "" gives the defaults).
   Ownership: *out is yours; release it with lbc_model_free.
   Errors: LBC_EINVAL, LBC_ENOTFOUND (unknown scenario), LBC_ECONFIG (bad
   parameters; lbc_last_error names the line and column in toml_params). */
LBC_API int lbc_model_create(lbc_model** out, const char* scenario, const char* toml_params);

/* Loads a script (Lua) model from a file. Its parameters are free-form.
   Nullable: toml_params.
   Ownership: *out is yours; release it with lbc_model_free.
   Errors: LBC_EINVAL, LBC_ENOTFOUND, LBC_ESCRIPT, LBC_EUNSUPPORTED (no Lua). */
LBC_API int lbc_model_create_script(lbc_model** out, const char* script_path,
                                    const char* toml_params);

/* Loads a script (Lua) model from its text (docs/lua-models.md).
   name: what errors cite, a file name say ("script" when NULL).
   toml_params: the script's parameters (its global table `params`) as TOML text.
   toml_options: the script engine's limits as TOML text, e.g.
   "memory_limit_mb = 64\ninstruction_limit = 1000000" (the keys are the
   "script_models" options of lbc_registry_json); NULL or "" for the defaults.
   Nullable: name, toml_params, toml_options.
   Ownership: *out is yours; release it with lbc_model_free.
   Errors: LBC_EINVAL, LBC_ECONFIG (bad options), LBC_ESCRIPT (the script does
   not load; lbc_last_error gives name as file and the line), LBC_EMODEL,
   LBC_EUNSUPPORTED (no Lua in this build). */
LBC_API int lbc_model_create_script_text(lbc_model** out, const char* script_text,
                                         const char* name, const char* toml_params,
                                         const char* toml_options);

/* Nullable: model. Planners made from the model stay valid. */
LBC_API void lbc_model_free(lbc_model* model);

typedef struct lbc_model_info {
  uint32_t struct_size; /* sizeof(lbc_model_info), set by lbc_model_info_init */
  int state_dim;
  int obs_dim;
  int num_actions;
  double discount;
  int max_steps;     /* the problem's default run length (steps) */
  int has_heuristic; /* 1 when the model provides a leaf heuristic */
} lbc_model_info;

LBC_API int lbc_model_info_init(lbc_model_info* info, size_t size);

/* Errors: LBC_EINVAL (NULL, or struct_size not set by lbc_model_info_init). */
LBC_API int lbc_model_get_info(const lbc_model* model, lbc_model_info* info);

/* The model's name ("light_dark_1d") into buf.
   Nullable: buf when capacity is 0; needed. Errors: LBC_EINVAL, LBC_EBUFSIZE. */
LBC_API int lbc_model_name(const lbc_model* model, char* buf, size_t capacity, size_t* needed);

/* The name of action index action (0 .. num_actions-1) into buf.
   Nullable: buf when capacity is 0; needed. Errors: LBC_EINVAL, LBC_EBUFSIZE. */
LBC_API int lbc_model_action_name(const lbc_model* model, int action, char* buf,
                                  size_t capacity, size_t* needed);

/* Draws a state of the initial belief b0 into state (state_dim values).
   Errors: LBC_EINVAL (NULL, or state_len != state_dim), LBC_EMODEL. */
LBC_API int lbc_model_sample_initial_state(const lbc_model* model, lbc_rng* rng, double* state,
                                           size_t state_len);

/* The generative step: from state and action draws next_state (state_dim
   values) and obs (obs_dim values), the reward and whether next_state is
   terminal. A host simulates its own world with this and feeds obs to
   lbc_planner_update.
   Nullable: reward, terminal.
   Errors: LBC_EINVAL (NULL, a length that is not the model's, a bad
   action), LBC_EMODEL (a non-finite reward). */
LBC_API int lbc_model_step(const lbc_model* model, const double* state, size_t state_len,
                           int action, lbc_rng* rng, double* next_state, size_t next_state_len,
                           double* obs, size_t obs_len, double* reward, int* terminal);

/* log Z(next_state, action, obs) into *out (-inf: impossible).
   Errors: LBC_EINVAL, LBC_EMODEL (NaN or +inf). */
LBC_API int lbc_model_obs_log_density(const lbc_model* model, const double* next_state,
                                      size_t state_len, int action, const double* obs,
                                      size_t obs_len, double* out);

/* *terminal = 1 when state is terminal. Errors: LBC_EINVAL. */
LBC_API int lbc_model_is_terminal(const lbc_model* model, const double* state, size_t state_len,
                                  int* terminal);

/* ---- planners ------------------------------------------------------------------ */

/* A solver instance with its search structures, its own model instance and
   the belief (a SIR particle filter). Thread-safety: one thread at a time;
   different planners may run in parallel. */
typedef struct lbc_planner lbc_planner;

/* Creates a planner of solver (see lbc_registry_json) for model.
   toml_params: the solver's parameters as TOML text. seed: all of the
   planner's randomness (search and belief filter) derives from it, as the
   experiment runner derives run seeds.
   Nullable: toml_params.
   Ownership: *out is yours; release it with lbc_planner_free. The planner
   keeps what it needs of model, which may be freed first.
   Errors: LBC_EINVAL, LBC_ENOTFOUND (unknown solver), LBC_ECONFIG (bad
   parameters), LBC_EUNSUPPORTED (the model lacks what the solver needs). */
LBC_API int lbc_planner_create(lbc_planner** out, const lbc_model* model, const char* solver,
                               const char* toml_params, uint64_t seed);

/* Nullable: planner. */
LBC_API void lbc_planner_free(lbc_planner* planner);

/* Starts a new run, as the experiment runner starts each of its runs: the
   planner gets a fresh instance of its model (nothing a script kept in its
   globals during the last run remains) and a fresh search. The search draws
   from the seed's planner stream at the first reset (as a runner run with
   this seed does) and from one derived from it and k at reset k = 1, 2, ...,
   so runs share no random numbers. The belief becomes n_particles samples of
   the initial belief b0, drawn from the filter's stream, which continues.
   Errors: LBC_EINVAL (NULL, n_particles 0), LBC_EMODEL, LBC_ESCRIPT. */
LBC_API int lbc_planner_reset(lbc_planner* planner, size_t n_particles);

/* Replaces the belief by the host's particles: n_particles rows of
   state_dim values, row-major, with natural-log weights (NULL: equal).
   Nullable: log_weights.
   Errors: LBC_EINVAL (NULL, n_particles 0, every weight -inf or a NaN). */
LBC_API int lbc_planner_set_belief(lbc_planner* planner, const double* states, size_t n_particles,
                                   const double* log_weights);

/* A planning budget: whichever limit is reached first ends planning. */
typedef struct lbc_budget {
  uint32_t struct_size; /* sizeof(lbc_budget), set by lbc_budget_init */
  double time_s;        /* wall-clock seconds; 0 = no time limit */
  int64_t episodes;     /* episodes (simulations); 0 = no episode limit. Episode
                           budgets are exactly reproducible. */
  int steps_left;       /* steps the run has left; 0 = the model's
                           max_steps minus the steps since lbc_planner_reset */
} lbc_budget;

/* Defaults: no limit set (the caller must set time_s or episodes). */
LBC_API int lbc_budget_init(lbc_budget* budget, size_t size);

/* Plans from the current belief and stores the chosen action index.
   Errors: LBC_EINVAL (NULL, no belief yet, no limit in the budget),
   LBC_EMODEL, LBC_EUNSUPPORTED. */
LBC_API int lbc_planner_plan(lbc_planner* planner, const lbc_budget* budget, int* action);

/* The real system executed action and returned obs (obs_dim values): the
   belief is updated by the SIR filter and the planner told (planners that
   keep their tree use it). A depleted filter recovers and logs a warning.
   Errors: LBC_EINVAL (NULL, action out of range, obs_len != obs_dim, no
   belief yet), LBC_EMODEL. */
LBC_API int lbc_planner_update(lbc_planner* planner, int action, const double* obs,
                               size_t obs_len);

/* The statistics of the last lbc_planner_plan. */
typedef struct lbc_plan_stats {
  uint32_t struct_size; /* sizeof(lbc_plan_stats), set by lbc_plan_stats_init */
  int action;           /* -1 before the first plan */
  int64_t episodes;     /* episodes run */
  int64_t terminal_samples;
  double plan_time_s;
  int max_depth_reached; /* deepest belief depth (root = 1) */
  int fallback_action;   /* 1 when no episode informed the choice */
  int num_actions;       /* the length root_q and root_weight need */
  /* Struct version 2 (after 0.1.0): the stored episodes the plan started
     from, kept from the previous step by LABECOP's episode reuse
     (reuse_episodes = true); 0 for every other solver. Not written when the
     caller's struct_size ends before it (a version-1 struct). */
  int64_t reused_episodes;
} lbc_plan_stats;

LBC_API int lbc_plan_stats_init(lbc_plan_stats* stats, size_t size);

/* Fills stats, and the estimate Q(b, a) and the visit count or weight of each root action
   into root_q and root_weight (NaN for actions never tried).
   Nullable: root_q, root_weight (then capacity is ignored).
   Errors: LBC_EINVAL, LBC_EBUFSIZE (capacity < num_actions; stats is still
   filled, so stats->num_actions says how much is needed). */
LBC_API int lbc_planner_get_stats(const lbc_planner* planner, lbc_plan_stats* stats,
                                  double* root_q, double* root_weight, size_t capacity);

/* The current belief. */
typedef struct lbc_belief_info {
  uint32_t struct_size; /* sizeof(lbc_belief_info), set by lbc_belief_info_init */
  size_t particles;
  int state_dim;
  double ess;           /* effective sample size */
  int depleted;         /* 1 when the last update found no consistent particle at first */
  int observation_ignored; /* 1 when the last update kept unweighted particles */
} lbc_belief_info;

LBC_API int lbc_belief_info_init(lbc_belief_info* info, size_t size);

/* Errors: LBC_EINVAL (NULL, or no belief yet). */
LBC_API int lbc_planner_belief_info(const lbc_planner* planner, lbc_belief_info* info);

/* Copies the particles (row-major, particles * state_dim values) and their
   log-weights. *n_particles is always set.
   Nullable: states, log_weights (then their capacity is ignored).
   Errors: LBC_EINVAL, LBC_EBUFSIZE (states_capacity < particles * state_dim
   or weights_capacity < particles). */
LBC_API int lbc_planner_belief_particles(const lbc_planner* planner, double* states,
                                         size_t states_capacity, double* log_weights,
                                         size_t weights_capacity, size_t* n_particles);

/* ---- experiments ----------------------------------------------------------------- */

/* An experiment file with its overrides, and the results of its last run.
   Thread-safety: one thread at a time, except lbc_experiment_cancel. */
typedef struct lbc_experiment lbc_experiment;

/* Reads an experiment file (TOML, docs/toml-reference.md). It is validated
   by lbc_experiment_check, _effective_config and _run, after the overrides.
   Ownership: *out is yours; release it with lbc_experiment_free.
   Errors: LBC_EINVAL, LBC_ENOTFOUND, LBC_EIO. */
LBC_API int lbc_experiment_open(lbc_experiment** out, const char* toml_path);

/* As lbc_experiment_open, from TOML text; name is what errors cite, and
   script paths are relative to its directory (the working directory when
   name is NULL).
   Nullable: name. Ownership: *out is yours. Errors: LBC_EINVAL. */
LBC_API int lbc_experiment_open_text(lbc_experiment** out, const char* toml_text,
                                     const char* name);

/* Nullable: experiment. */
LBC_API void lbc_experiment_free(lbc_experiment* experiment);

/* Overrides a key by its dotted path, "KEY=VALUE" with VALUE as TOML
   ("solver.pomcp.c=30", "model.params.noise=0.5"); a VALUE that is not TOML
   is taken as a string. Problems are reported when the file is validated.
   Errors: LBC_EINVAL (NULL, no '='). */
LBC_API int lbc_experiment_set(lbc_experiment* experiment, const char* key_equals_value);

/* Runs only the [[solver]] entries with this label (or name); repeatable.
   Errors: LBC_EINVAL. An unknown label fails lbc_experiment_run. */
LBC_API int lbc_experiment_select_solver(lbc_experiment* experiment, const char* label);

/* The per-run result file (JSON Lines when it ends in .jsonl, else CSV).
   Nullable: path (NULL or "" writes no file). Errors: LBC_EINVAL. */
LBC_API int lbc_experiment_set_output(lbc_experiment* experiment, const char* path);

/* With resume nonzero, runs already in the output file are skipped.
   Errors: LBC_EINVAL. */
LBC_API int lbc_experiment_set_resume(lbc_experiment* experiment, int resume);

/* Per-step traces (JSON Lines, docs/traces.md): the true state, action,
   observation, reward and a sample of belief_rows particles per step of every
   run, written as each run finishes (appended when resuming).
   Nullable: path (NULL or "" writes no trace). Errors: LBC_EINVAL. */
LBC_API int lbc_experiment_set_trace(lbc_experiment* experiment, const char* path,
                                     int64_t belief_rows);

/* Overrides of [experiment] and [planning] (as the CLI's --threads, --runs,
   --seed, --max-steps, --episodes and --time). threads 0 = all cores;
   max_steps 0 = the model's default. Values are checked at validation.
   Errors: LBC_EINVAL (NULL). */
LBC_API int lbc_experiment_set_threads(lbc_experiment* experiment, int64_t threads);
LBC_API int lbc_experiment_set_runs(lbc_experiment* experiment, int64_t runs);
LBC_API int lbc_experiment_set_seed(lbc_experiment* experiment, uint64_t seed);
LBC_API int lbc_experiment_set_max_steps(lbc_experiment* experiment, int64_t max_steps);
LBC_API int lbc_experiment_set_episodes(lbc_experiment* experiment, int64_t episodes);
LBC_API int lbc_experiment_set_time(lbc_experiment* experiment, double time_s);

/* The command line recorded in the result file's meta record.
   Nullable: text. Errors: LBC_EINVAL. */
LBC_API int lbc_experiment_set_command_line(lbc_experiment* experiment, const char* text);

/* Binds model under name for this experiment: a file's [model] table with
   host = "NAME" (docs/toml-reference.md) then plans on it, in every run and
   worker thread. Binding the same name again replaces the model.
   Ownership: the experiment keeps what it needs of model, which may be freed.
   Errors: LBC_EINVAL (NULL, or an empty name). */
LBC_API int lbc_experiment_bind_model(lbc_experiment* experiment, const char* name,
                                      const lbc_model* model);

/* Validates the file with its overrides, also building each model and one
   planner per solver (so a bad script or an unsupported solver is found).
   *n_errors gets the number of problems; the message of lbc_last_error holds
   all of them, one per line as file:line:column: error: ..., and
   lbc_experiment_report the same with source excerpts.
   Nullable: n_errors.
   Errors: LBC_EINVAL, LBC_ECONFIG (the file has problems), LBC_EIO. */
LBC_API int lbc_experiment_check(lbc_experiment* experiment, int* n_errors);

/* The problems of the last validation, each followed by its source line and
   a caret under the column ("" when there were none).
   Nullable: buf when capacity is 0; needed. Errors: LBC_EINVAL, LBC_EBUFSIZE. */
LBC_API int lbc_experiment_report(const lbc_experiment* experiment, char* buf, size_t capacity,
                                  size_t* needed);

/* The effective configuration as TOML, every default filled in.
   Nullable: buf when capacity is 0; needed.
   Errors: LBC_EINVAL, LBC_ECONFIG, LBC_EBUFSIZE. */
LBC_API int lbc_experiment_effective_config(lbc_experiment* experiment, char* buf,
                                            size_t capacity, size_t* needed);

/* Passed to the progress callback after each run. */
typedef struct lbc_progress {
  uint32_t struct_size;
  int64_t done;  /* runs finished in this session */
  int64_t total; /* runs to do in this session (resumed runs excluded) */
  int64_t failed;
  double elapsed_s;
  double eta_s;        /* estimated time remaining */
  const char* solver;  /* label of the run that just finished; borrowed for the call */
  const char* point;   /* its sweep point ("" without sweep); borrowed for the call */
  double running_mean; /* that solver's mean discounted return so far (NaN: none) */
  int64_t solver_runs; /* runs behind running_mean */
} lbc_progress;

/* Called after every run, one call at a time (from a worker thread);
   returning nonzero cancels the experiment after the runs in flight. */
typedef int (*lbc_progress_fn)(const lbc_progress* progress, void* payload);

/* Validates and runs the experiment: every solver on every run of every sweep
   point, spread over the threads, each run appended to the output file as it
   finishes. Results do not depend on the thread count.
   Nullable: progress, payload.
   Errors: LBC_EINVAL, LBC_ECONFIG, LBC_ENOTFOUND (an unknown solver label),
   LBC_EIO, LBC_EUNSUPPORTED, LBC_ECANCELLED (stopped early; the results so
   far are available), LBC_ERUNFAILED (finished, but some runs failed; the
   message names the first). */
LBC_API int lbc_experiment_run(lbc_experiment* experiment, lbc_progress_fn progress,
                               void* payload);

/* Asks a running lbc_experiment_run to stop after the runs in flight.
   Thread-safety: safe from any thread while the run is in progress.
   Errors: LBC_EINVAL. */
LBC_API int lbc_experiment_cancel(lbc_experiment* experiment);

/* The summary of the last run as JSON:
   {"model", "runs", "seed", "results": [{"solver", "runs", "mean", "ci95",
   "std", "mean_steps", "mean_episodes_per_step", "mean_plan_time_s",
   "params", ...}]}.
   Nullable: buf when capacity is 0; needed.
   Errors: LBC_EINVAL (NULL, or not run yet), LBC_EBUFSIZE. */
LBC_API int lbc_experiment_summary_json(const lbc_experiment* experiment, char* buf,
                                        size_t capacity, size_t* needed);

/* The summary of the last run as CSV, what labecop-cli prints for --format
   csv: a header line, then one line per row of lbc_experiment_result, every
   line ending in '\n'. The columns: point, solver, solver_name, runs, failed,
   mean, ci95, std, mean_undiscounted, mean_steps, mean_episodes_per_step,
   median_episodes_per_step, mean_plan_time_s, se. A field with a comma, a quote or
   a line break is quoted (quotes doubled, line breaks turned into spaces);
   NaN is an empty field.
   Nullable: buf when capacity is 0; needed.
   Errors: LBC_EINVAL (NULL, or not run yet), LBC_EBUFSIZE. */
LBC_API int lbc_experiment_summary_csv(const lbc_experiment* experiment, char* buf,
                                       size_t capacity, size_t* needed);

/* Counts of the last run. */
typedef struct lbc_run_stats {
  uint32_t struct_size; /* sizeof(lbc_run_stats), set by lbc_run_stats_init */
  int64_t new_runs;
  int64_t resumed_runs;
  int64_t failed_runs;
  int cancelled;
  int threads;
} lbc_run_stats;

LBC_API int lbc_run_stats_init(lbc_run_stats* stats, size_t size);

/* Errors: LBC_EINVAL (NULL, or not run yet). */
LBC_API int lbc_experiment_run_stats(const lbc_experiment* experiment, lbc_run_stats* stats);

/* One summary row: a solver entry at a sweep point. */
typedef struct lbc_result_row {
  uint32_t struct_size;    /* sizeof(lbc_result_row), set by lbc_result_row_init */
  const char* solver;      /* the entry's label */
  const char* solver_name; /* the registry's solver name */
  const char* point;       /* the sweep point ("" without sweep) */
  int64_t runs;            /* runs without error: the n of the statistics */
  int64_t failed;
  double mean; /* mean discounted return */
  double ci95; /* t(0.975, runs-1) * std / sqrt(runs) (docs/results.md); NaN below 2 runs */
  double std;
  double mean_undiscounted;
  double mean_steps;
  double mean_episodes_per_step;
  double median_episodes_per_step;
  double mean_plan_time_s;
} lbc_result_row;

LBC_API int lbc_result_row_init(lbc_result_row* row, size_t size);

/* The number of summary rows of the last run. Errors: LBC_EINVAL. */
LBC_API int lbc_experiment_result_count(const lbc_experiment* experiment, size_t* count);

/* Summary row index of the last run.
   Ownership: the strings are borrowed; valid until the next run or free.
   Errors: LBC_EINVAL (NULL, not run, index out of range). */
LBC_API int lbc_experiment_result(const lbc_experiment* experiment, size_t index,
                                  lbc_result_row* row);

/* ---- shards and merged result files (docs/cluster.md) ---------------------- */

/* Runs only shard index of count (1 <= index <= count): the (point, run)
   pairs numbered index-1 modulo count, every solver of a pair together.
   Errors: LBC_EINVAL (NULL, index or count out of range). */
LBC_API int lbc_experiment_set_shard(lbc_experiment* experiment, int64_t index, int64_t count);

/* Runs only runs from to to-1 (0 <= from < to; to < 0: to the last run).
   Errors: LBC_EINVAL (NULL, a range out of order). */
LBC_API int lbc_experiment_set_run_range(lbc_experiment* experiment, int64_t from, int64_t to);

/* Runs only this sweep point, by index (from 0, "3") or label ("light=2");
   repeatable. Errors: LBC_EINVAL. An unknown point fails lbc_experiment_run
   with LBC_ENOTFOUND. */
LBC_API int lbc_experiment_select_point(lbc_experiment* experiment, const char* index_or_label);

/* Opens the experiment that count result files hold (shards or sessions of
   one experiment) with its summary as if it had just run: the _summary_json,
   _summary_csv, _result, _run_stats and _paired_ functions read it, and
   lbc_experiment_report gives its warnings (files from different hosts or
   CPU counts), one a line. Each (point, solver, run) counts once. Such an
   experiment cannot run (LBC_EINVAL).
   Ownership: *out is yours; release it with lbc_experiment_free.
   Errors: LBC_EINVAL, LBC_EIO (unreadable or malformed file), LBC_ECONFIG
   (files written by different configurations: the message names both). */
LBC_API int lbc_experiment_open_results(lbc_experiment** out, const char* const* paths,
                                        size_t count);

/* Paired comparisons of the last run (or opened results): for each sweep point
   and each pair of solver entries a, b (a first in the file), the mean of
   return(a) - return(b) over the runs both finished, with n, std, standard
   error and Student-t 95% half-width. As JSON, an array of {"point",
   "solver_a", "solver_b", "runs", "mean_difference", "ci95", "std", "se"};
   as CSV, a header line and one line each with those columns.
   Nullable: buf when capacity is 0; needed.
   Errors: LBC_EINVAL (NULL, or not run yet), LBC_EBUFSIZE. */
LBC_API int lbc_experiment_paired_json(const lbc_experiment* experiment, char* buf,
                                       size_t capacity, size_t* needed);
LBC_API int lbc_experiment_paired_csv(const lbc_experiment* experiment, char* buf,
                                      size_t capacity, size_t* needed);

#ifdef __cplusplus
} /* extern "C" */
#endif

/* Parts of this header kept in their own files (include labecop.h, not them): */
#include "labecop/labecop_params.h"     /* typed registry and typed parameters */
#include "labecop/labecop_host_model.h" /* models the host implements as callbacks */

#endif /* LABECOP_H */
