/* Frozen copies of every struct of labecop.h that begins with struct_size, as
   version 1 (labecop 0.1.0) published them. Never edit these: they stand for
   a caller compiled against the first header, which every later library must
   keep accepting (docs/c-api.md, "Struct versions"). When a struct grows in
   labecop.h, its copy here stays as it is. */
#ifndef LABECOP_TESTS_CAPI_FROZEN_V1_H
#define LABECOP_TESTS_CAPI_FROZEN_V1_H

#include <stddef.h>
#include <stdint.h>

typedef struct lbc_model_info_v1 {
  uint32_t struct_size;
  int state_dim;
  int obs_dim;
  int num_actions;
  double discount;
  int max_steps;
  int has_heuristic;
} lbc_model_info_v1;

typedef struct lbc_budget_v1 {
  uint32_t struct_size;
  double time_s;
  int64_t episodes;
  int steps_left;
} lbc_budget_v1;

typedef struct lbc_plan_stats_v1 {
  uint32_t struct_size;
  int action;
  int64_t episodes;
  int64_t terminal_samples;
  double plan_time_s;
  int max_depth_reached;
  int fallback_action;
  int num_actions;
} lbc_plan_stats_v1;

typedef struct lbc_belief_info_v1 {
  uint32_t struct_size;
  size_t particles;
  int state_dim;
  double ess;
  int depleted;
  int observation_ignored;
} lbc_belief_info_v1;

typedef struct lbc_progress_v1 {
  uint32_t struct_size;
  int64_t done;
  int64_t total;
  int64_t failed;
  double elapsed_s;
  double eta_s;
  const char* solver;
  const char* point;
  double running_mean;
  int64_t solver_runs;
} lbc_progress_v1;

typedef struct lbc_run_stats_v1 {
  uint32_t struct_size;
  int64_t new_runs;
  int64_t resumed_runs;
  int64_t failed_runs;
  int cancelled;
  int threads;
} lbc_run_stats_v1;

typedef struct lbc_result_row_v1 {
  uint32_t struct_size;
  const char* solver;
  const char* solver_name;
  const char* point;
  int64_t runs;
  int64_t failed;
  double mean;
  double ci95;
  double std;
  double mean_undiscounted;
  double mean_steps;
  double mean_episodes_per_step;
  double median_episodes_per_step;
  double mean_plan_time_s;
} lbc_result_row_v1;

struct lbc_rng;

typedef struct lbc_model_callbacks_v1 {
  uint32_t struct_size;
  const char* name;
  int state_dim;
  int obs_dim;
  int num_actions;
  const char* const* action_names;
  double discount;
  int max_steps;
  int (*sample_initial_state)(void* payload, struct lbc_rng* rng, double* state);
  int (*step)(void* payload, const double* state, int action, struct lbc_rng* rng,
              double* next_state, double* obs, double* reward, int* terminal);
  int (*obs_log_density)(void* payload, const double* next_state, int action, const double* obs,
                         double* log_density);
  int (*obs_log_density_batch)(void* payload, const double* states, size_t n, int action,
                               const double* obs, double* log_densities);
  int (*predict_gaussian_observation)(void* payload, const double* next_state, int action,
                                      double* mean, double* std, int* is_gaussian);
  int (*is_terminal)(void* payload, const double* state, int* terminal);
  int (*heuristic)(void* payload, const double* state, int prev_action, int depth, double* value);
  int (*rollout_action)(void* payload, const double* state, struct lbc_rng* rng, int* action);
  int (*despot_upper_bound)(void* payload, const double* state, double* value);
  int (*particle_lower_bound)(void* payload, const double* state, double* value);
  int (*sample_consistent_states)(void* payload, int action, const double* obs, size_t n,
                                  struct lbc_rng* rng, double* states, size_t* written);
  void* (*payload_clone)(void* payload);
  void (*payload_free)(void* payload);
  int has_reward_bounds;
  double reward_min;
  double reward_max;
  int particle_lower_bound_action;
  int deterministic_transitions;
  const int* observation_informative;
  const double* observation_lo;
  const double* observation_hi;
} lbc_model_callbacks_v1;

#endif
