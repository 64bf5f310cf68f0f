// Host models of the C ABI: a labecop::Model over a table of C callbacks.
#include "handles.hpp"
#include "internal.hpp"

using namespace lbc_detail;

extern "C" {

LBC_API int lbc_model_callbacks_init(lbc_model_callbacks* cb, size_t size) {
  if (!init_struct(cb, size))
    return invalid("lbc_model_callbacks_init: NULL, or size < sizeof(lbc_model_callbacks)");
  return LBC_OK;
}

LBC_API int lbc_model_create_callbacks(lbc_model** out, const lbc_model_callbacks* /*cb*/,
                                       void* /*payload*/) {
  if (out) *out = nullptr;
  return set_error(LBC_EUNSUPPORTED, "lbc_model_create_callbacks: not implemented yet");
}

LBC_API void lbc_callback_set_error(const char* /*message*/) {}

LBC_API int lbc_rng_normal(lbc_rng* rng, double* out) {
  if (!rng || !out) return invalid("lbc_rng_normal: rng or out is NULL");
  *out = rng->rng.normal();
  return LBC_OK;
}

LBC_API int lbc_rng_uint64(lbc_rng* rng, uint64_t* out) {
  if (!rng || !out) return invalid("lbc_rng_uint64: rng or out is NULL");
  *out = rng->rng.next_u64();
  return LBC_OK;
}

LBC_API int lbc_rng_integer(lbc_rng* rng, int64_t lo, int64_t hi, int64_t* out) {
  if (!rng || !out) return invalid("lbc_rng_integer: rng or out is NULL");
  if (lo > hi) return invalid("lbc_rng_integer: lo > hi");
  *out = rng->rng.integer(lo, hi);
  return LBC_OK;
}

LBC_API int lbc_experiment_bind_model(lbc_experiment* /*experiment*/, const char* /*name*/,
                                      const lbc_model* /*model*/) {
  return set_error(LBC_EUNSUPPORTED, "lbc_experiment_bind_model: not implemented yet");
}

}  // extern "C"
