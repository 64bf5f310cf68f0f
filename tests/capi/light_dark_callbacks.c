/* LightDark1D as C callbacks; see light_dark_callbacks.h. Every formula and
   every random draw follows scenarios/light_dark_1d/light_dark_1d.cpp. */
#include "light_dark_callbacks.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { kClamp = 60, kWidth = 2 * kClamp + 1, kDeclare = 2, kInitMin = -30, kInitMax = 30 };
static const int kMoves[5] = {-10, -1, 0, 1, 10};
static const char* const kActionNames[5] = {"-10", "-1", "0", "+1", "+10"};
static const int kInformative[5] = {1, 1, 0, 1, 1};
static const double kObsLo[1] = {-kClamp};
static const double kObsHi[1] = {kClamp};
static const double kLight = 10.0;
static const double kSigmaMin = 1e-4;
static const double kDiscount = 0.95;
static const double kTerminal = kClamp + 1;
static const double kHalfLog2Pi = 0.91893853320467274178;

static double clamp_position(double s) {
  return s < -kClamp ? -kClamp : (s > kClamp ? kClamp : s);
}

static double sigma(double s) { return fabs(s - kLight) + kSigmaMin; }

/* Fewest moves from each position to 0 (breadth-first from 0 over the
   predecessors), then V* = -(1 - g^n) / (1 - g) + 100 g^n. */
void light_dark_payload_init(light_dark_payload* p) {
  int moves[kWidth];
  int queue[kWidth];
  int head = 0, tail = 0;
  memset(p, 0, sizeof *p);
  for (int i = 0; i < kWidth; ++i) moves[i] = -1;
  moves[kClamp] = 0;
  queue[tail++] = 0;
  while (head < tail) {
    const int s = queue[head++];
    for (int from = -kClamp; from <= kClamp; ++from)
      for (int a = 0; a < 5; ++a) {
        if (kMoves[a] == 0) continue;
        int next = from + kMoves[a];
        next = next < -kClamp ? -kClamp : (next > kClamp ? kClamp : next);
        if (next == s && moves[from + kClamp] < 0) {
          moves[from + kClamp] = moves[s + kClamp] + 1;
          queue[tail++] = from;
        }
      }
  }
  for (int i = 0; i < kWidth; ++i) {
    const double gn = pow(kDiscount, moves[i]);
    p->value[i] = -(1.0 - gn) / (1.0 - kDiscount) + 100.0 * gn;
  }
}

static double fully_observed_value(const light_dark_payload* p, double s) {
  if (s == kTerminal) return 0.0;
  return p->value[lround(s) + kClamp];
}

/* Marks a callback running on p, counting overlaps (there must be none: the
   library serialises calls on a shared payload, and a clone is used by one
   thread at a time). */
static void enter(void* payload) {
  light_dark_payload* p = (light_dark_payload*)payload;
  if (p->in_call) ++p->overlaps;
  p->in_call = 1;
}

static int leave(void* payload, int status) {
  ((light_dark_payload*)payload)->in_call = 0;
  return status;
}

static int sample_initial_state(void* payload, lbc_rng* rng, double* state) {
  int64_t s = 0;
  enter(payload);
  if (lbc_rng_integer(rng, kInitMin, kInitMax, &s) != LBC_OK) return leave(payload, 1);
  state[0] = (double)s;
  return leave(payload, 0);
}

static int step(void* payload, const double* state, int action, lbc_rng* rng, double* next_state,
                double* obs, double* reward, int* terminal) {
  double z = 0.0;
  enter(payload);
  if (action == kDeclare) {
    next_state[0] = kTerminal;
    obs[0] = 0.0;
    *reward = state[0] == 0.0 ? 100.0 : -100.0;
    *terminal = 1;
    return leave(payload, 0);
  }
  next_state[0] = clamp_position(state[0] + kMoves[action]);
  if (lbc_rng_normal(rng, &z) != LBC_OK) return leave(payload, 1);
  obs[0] = next_state[0] + sigma(next_state[0]) * z;
  *reward = -1.0;
  return leave(payload, 0);
}

static double log_density(double s, int action, double o) {
  if (action == kDeclare || s == kTerminal) return 0.0;
  const double sd = sigma(s);
  const double z = (o - s) / sd;
  return -0.5 * z * z - log(sd) - kHalfLog2Pi;
}

static int obs_log_density(void* payload, const double* next_state, int action, const double* obs,
                           double* out) {
  enter(payload);
  *out = log_density(next_state[0], action, obs[0]);
  return leave(payload, 0);
}

static int obs_log_density_batch(void* payload, const double* states, size_t n, int action,
                                 const double* obs, double* out) {
  enter(payload);
  for (size_t i = 0; i < n; ++i) out[i] = log_density(states[i], action, obs[0]);
  return leave(payload, 0);
}

static int predict_gaussian_observation(void* payload, const double* next_state, int action,
                                        double* mean, double* std, int* is_gaussian) {
  enter(payload);
  *is_gaussian = !(action == kDeclare || next_state[0] == kTerminal);
  if (*is_gaussian) {
    mean[0] = next_state[0];
    std[0] = sigma(next_state[0]);
  }
  return leave(payload, 0);
}

static int is_terminal(void* payload, const double* state, int* terminal) {
  (void)payload;
  *terminal = state[0] == kTerminal;
  return 0;
}

static int heuristic(void* payload, const double* state, int prev_action, int depth,
                     double* value) {
  (void)prev_action;
  (void)depth;
  enter(payload);
  *value = fully_observed_value((const light_dark_payload*)payload, state[0]);
  return leave(payload, 0);
}

/* The constant upper bound 100 of Sunberg's DESPOT set-up. */
static int despot_upper_bound(void* payload, const double* state, double* value) {
  (void)payload;
  *value = state[0] == kTerminal ? 0.0 : 100.0;
  return 0;
}

/* The blind policy "declare now". */
static int particle_lower_bound(void* payload, const double* state, double* value) {
  (void)payload;
  *value = state[0] == kTerminal ? 0.0 : (state[0] == 0.0 ? 100.0 : -100.0);
  return 0;
}

/* Every position weighted by how well it explains obs. */
static int sample_consistent_states(void* payload, int action, const double* obs, size_t n,
                                    lbc_rng* rng, double* states, size_t* written) {
  double logw[kWidth], cumulative[kWidth];
  double m = -INFINITY, total = 0.0;
  (void)payload;
  *written = 0;
  if (action == kDeclare) return 0;
  for (int i = 0; i < kWidth; ++i) {
    logw[i] = log_density((double)(i - kClamp), action, obs[0]);
    if (logw[i] > m) m = logw[i];
  }
  if (!isfinite(m)) return 0;
  for (int i = 0; i < kWidth; ++i) cumulative[i] = total += exp(logw[i] - m);
  for (size_t k = 0; k < n; ++k) {
    double u = 0.0;
    int i = 0;
    if (lbc_rng_uniform(rng, &u) != LBC_OK) return 1;
    u *= total;
    while (i < kWidth - 1 && !(cumulative[i] > u)) ++i; /* std::upper_bound, clamped */
    states[k] = (double)(i - kClamp);
  }
  *written = n;
  return 0;
}

static void* payload_clone(void* payload) {
  light_dark_payload* p = (light_dark_payload*)payload;
  light_dark_payload* c = (light_dark_payload*)malloc(sizeof *c);
  if (!c) return NULL;
  memcpy(c, p, sizeof *c);
  c->origin = p;
  c->in_call = c->overlaps = 0;
  ++p->clones;
  return c;
}

static void payload_free(void* payload) {
  light_dark_payload* c = (light_dark_payload*)payload;
  ++c->origin->frees; /* the library calls payload_clone and payload_free one at a time */
  c->origin->overlaps += c->overlaps;
  free(c);
}

void light_dark_callbacks(lbc_model_callbacks* cb, int gaussian, int clone) {
  cb->name = "light_dark_c";
  cb->state_dim = 1;
  cb->obs_dim = 1;
  cb->num_actions = 5;
  cb->action_names = kActionNames;
  cb->discount = kDiscount;
  cb->max_steps = 100;
  cb->sample_initial_state = sample_initial_state;
  cb->step = step;
  cb->obs_log_density = obs_log_density;
  cb->obs_log_density_batch = obs_log_density_batch;
  cb->predict_gaussian_observation = gaussian ? predict_gaussian_observation : NULL;
  cb->is_terminal = is_terminal;
  cb->heuristic = heuristic;
  cb->despot_upper_bound = despot_upper_bound;
  cb->particle_lower_bound = particle_lower_bound;
  cb->sample_consistent_states = sample_consistent_states;
  cb->payload_clone = clone ? payload_clone : NULL;
  cb->payload_free = clone ? payload_free : NULL;
  cb->has_reward_bounds = 1;
  cb->reward_min = -100.0;
  cb->reward_max = 100.0;
  cb->particle_lower_bound_action = kDeclare;
  cb->deterministic_transitions = 1;
  cb->observation_informative = kInformative;
  cb->observation_lo = kObsLo;
  cb->observation_hi = kObsHi;
}
