/* The 1-D light-dark problem (docs/scenarios.md, LightDark) as a host model of
   C callbacks, written to draw and compute exactly as the native scenario
   light_dark_1d with its default parameters, so that both give the same
   plans. Used by the C ABI tests and the callback-model benchmark. */
#ifndef LABECOP_TESTS_LIGHT_DARK_CALLBACKS_H
#define LABECOP_TESTS_LIGHT_DARK_CALLBACKS_H

#include <labecop/labecop.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The payload: the fully observable values V*(s), s = -clamp .. clamp, and
   call counters the tests read. */
typedef struct light_dark_payload {
  double value[121];
  int clones;  /* payload_clone calls (the library makes them one at a time) */
  int frees;   /* payload_free calls of the original's clones */
  struct light_dark_payload* origin; /* the host's payload a clone came from */
  int in_call; /* nonzero while a callback runs on this payload */
  int overlaps; /* callbacks that found another one running on this payload */
} light_dark_payload;

void light_dark_payload_init(light_dark_payload* p);

/* Fills cb (after lbc_model_callbacks_init) with the light-dark callbacks.
   gaussian: with the predict_gaussian_observation callback; clone: with
   payload_clone / payload_free (one payload per instance). */
void light_dark_callbacks(lbc_model_callbacks* cb, int gaussian, int clone);

#ifdef __cplusplus
}
#endif

#endif
