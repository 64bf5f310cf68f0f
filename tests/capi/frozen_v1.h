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

#endif
