/* labecop_host_model.h: models the host implements as C callbacks (docs/c-api.md, "Host models").
   Part of labecop.h, which includes it: include labecop.h, not this file.
   The conventions of labecop.h hold here too. */
#ifndef LABECOP_HOST_MODEL_H
#define LABECOP_HOST_MODEL_H

#ifndef LABECOP_H
#error "include labecop/labecop.h, not this file"
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- host models --------------------------------------------------------------- */

/* A model the host implements as C functions (docs/c-api.md, "Host models").
   Every callback returns LBC_OK (0), or nonzero for a failure, which the
   library reports as LBC_EMODEL naming the model and the callback:
   "host model 'NAME': callback step returned 3: MESSAGE", with MESSAGE set by
   lbc_callback_set_error. A NaN or +inf log-density, a non-finite reward or a
   non-finite value in a state the callback wrote is an LBC_EMODEL error too.
   Inside an experiment such an error fails that run alone; lbc_planner_*
   return it. States are state_dim doubles, observations obs_dim doubles,
   actions 0 .. num_actions-1.

   Randomness: the lbc_rng* handed to a callback is the solver's (or filter's)
   own generator, not a copy: draw from it with lbc_rng_uniform / _normal /
   _integer / _uint64 and runs stay reproducible at a fixed seed. It is valid
   for the call only; do not free, reseed or keep it.

   Threads: the library makes one model instance per planner, per experiment
   run and per worker thread; one instance is used by one thread at a time.
   With payload_clone every instance gets its own payload,
   payload_clone(payload), and the callbacks of different instances may run
   at the same time on different threads (payload_clone and payload_free are
   called one at a time, from any thread). Without payload_clone every
   instance shares the host's payload and the library serialises every
   callback call on it with one mutex per lbc_model_create_callbacks, so the
   host needs no locking (and gets no parallel speed-up). Callbacks must not
   call lbc_model_*, lbc_planner_* or lbc_experiment_* functions (that mutex
   is not recursive); the lbc_rng_* functions and lbc_callback_set_error are
   fine. A callback must not unwind: a C++ host catches its exceptions inside
   and returns nonzero.

   Lifetime: payload (and the host's memory it reaches) must stay valid as long
   as the lbc_model or anything made from it (planners, experiments it is bound
   to) lives. The strings and arrays of the table are copied. */

typedef struct lbc_model_callbacks {
  uint32_t struct_size; /* sizeof(lbc_model_callbacks), set by lbc_model_callbacks_init */
  const char* name;     /* the model's name in errors and results; copied */
  int state_dim;        /* > 0 */
  int obs_dim;          /* > 0 */
  int num_actions;      /* > 0 */
  const char* const* action_names; /* num_actions strings, copied; NULL: "a0", "a1", ... */
  double discount;                 /* in (0, 1] */
  int max_steps;                   /* default run length (steps), > 0 */

  /* ---- required -------------------------------------------------------- */
  /* A state of the initial belief b0 into state. */
  int (*sample_initial_state)(void* payload, lbc_rng* rng, double* state);
  /* The generative model: from state and action draw next_state, obs, the
     reward and *terminal (1 when next_state is terminal; preset to 0). */
  int (*step)(void* payload, const double* state, int action, lbc_rng* rng, double* next_state,
              double* obs, double* reward, int* terminal);
  /* log Z(next_state, action, obs), natural log, up to a constant that
     depends only on (action, obs); -INFINITY: impossible. */
  int (*obs_log_density)(void* payload, const double* next_state, int action, const double* obs,
                         double* log_density);

  /* ---- optional: NULL when absent ------------------------------------- */
  /* log Z of n states (row-major, n * state_dim values) into log_densities;
     without it the library calls obs_log_density n times. */
  int (*obs_log_density_batch)(void* payload, const double* states, size_t n, int action,
                               const double* obs, double* log_densities);
  /* For Gaussian observations o = mean + N(0, std_k^2) per component: set
     *is_gaussian = 1 and mean, std (obs_dim values each) when that holds for
     (next_state, action), and obs_log_density must then be exactly the
     normalised Gaussian log-density; LABECOP caches the prediction
     (docs/solvers.md, LABECOP). *is_gaussian = 0 otherwise. */
  int (*predict_gaussian_observation)(void* payload, const double* next_state, int action,
                                      double* mean, double* std, int* is_gaussian);
  /* *terminal = 1 when state is terminal. NULL: a state is terminal only
     when step says so. */
  int (*is_terminal)(void* payload, const double* state, int* terminal);
  /* A leaf value of state, reached at depth (root = 1) by prev_action; 0 for
     terminal states; it must not read what the agent could not know.
     NULL: random rollouts (or rollout_action) estimate leaves. */
  int (*heuristic)(void* payload, const double* state, int prev_action, int depth,
                   double* value);
  /* The rollout policy of the default leaf estimate: *action in 0 ..
     num_actions-1, or -1 for a uniformly random one. */
  int (*rollout_action)(void* payload, const double* state, lbc_rng* rng, int* action);
  /* DESPOT's upper bound U(state) >= the value of every policy from state.
     NULL: the reward bounds give max(r_max, 0) / (1 - discount). */
  int (*despot_upper_bound)(void* payload, const double* state, double* value);
  /* DESPOT's lower bound: the value from state of one blind action sequence
     starting with particle_lower_bound_action. NULL: the reward bounds give
     min(r_min, 0) / (1 - discount). */
  int (*particle_lower_bound)(void* payload, const double* state, double* value);
  /* States consistent with (action, obs) for the belief filter's depletion
     recovery: up to n rows (n * state_dim values) into states, their number
     into *written (0: none; more than n is an error). */
  int (*sample_consistent_states)(void* payload, int action, const double* obs, size_t n,
                                  lbc_rng* rng, double* states, size_t* written);
  /* One payload per model instance: returns a new payload for an instance
     (NULL: failure), released by payload_free. NULL: all instances share
     payload and their calls are serialised. */
  void* (*payload_clone)(void* payload);
  /* Frees a payload made by payload_clone (never the host's original). */
  void (*payload_free)(void* payload);

  /* ---- optional facts ------------------------------------------------- */
  int has_reward_bounds; /* 1: every one-step reward lies in [reward_min, reward_max] */
  double reward_min;
  double reward_max;
  int particle_lower_bound_action; /* the first action of particle_lower_bound's policy */
  int deterministic_transitions;   /* 1: step's next_state depends on (state, action) only,
                                      so the filter's re-proposing cannot help */
  const int* observation_informative; /* num_actions flags, copied; 0: log Z is constant over
                                         states for that action (no re-weighting).
                                         NULL: every action informative */
  const double* observation_lo;       /* obs_dim bounds each, copied, for the distance */
  const double* observation_hi;       /* discretiser's scaling; NULL: unbounded */
} lbc_model_callbacks;

/* Zeroes the table (every field 0 or NULL; discount and max_steps must then
   be set) and sets struct_size. Errors: LBC_EINVAL (NULL, or size < sizeof(lbc_model_callbacks)). */
LBC_API int lbc_model_callbacks_init(lbc_model_callbacks* cb, size_t size);

/* Makes a model of the host's callbacks; it works wherever a native model
   does (lbc_planner_create, lbc_model_step, lbc_experiment_bind_model).
   Nullable: payload (then callbacks receive NULL).
   Ownership: *out is yours; release it with lbc_model_free. payload stays the
   host's (see Lifetime above).
   Errors: LBC_EINVAL (NULL, struct_size not set by lbc_model_callbacks_init
   or newer than this library, a dimension <= 0, a required callback NULL,
   discount outside (0, 1], max_steps <= 0, payload_clone without
   payload_free; the message names the field). */
LBC_API int lbc_model_create_callbacks(lbc_model** out, const lbc_model_callbacks* cb,
                                       void* payload);

/* From inside a failing callback: the message the library reports with its
   LBC_EMODEL error. It is kept per thread until the library reads it after
   the next failing callback on this thread, so set it just before returning
   nonzero. Nullable: message. Thread-safety: per thread. */
LBC_API void lbc_callback_set_error(const char* message);

#ifdef __cplusplus
}
#endif

#endif /* LABECOP_HOST_MODEL_H */
