// Random generators of the C ABI: the host's own, and the views host model
// callbacks receive (same functions, so both draw exactly as rng.hpp does).
#include <cstdint>
#include <memory>

#include "handles.hpp"
#include "internal.hpp"

using namespace lbc_detail;

extern "C" {

LBC_API int lbc_rng_create(lbc_rng** out, uint64_t seed) {
  return guard([&] {
    if (!out) return invalid("lbc_rng_create: out is NULL");
    auto owned = std::make_unique<labecop::Rng>(seed);
    labecop::Rng* stream = owned.get();
    *out = new lbc_rng{stream, std::move(owned)};
    return LBC_OK;
  });
}

LBC_API void lbc_rng_free(lbc_rng* rng) {
  // A callback's view lives on the library's stack: freeing it is ignored.
  if (rng && rng->owned) delete rng;
}

LBC_API int lbc_rng_reseed(lbc_rng* rng, uint64_t seed) {
  if (!rng) return invalid("lbc_rng_reseed: rng is NULL");
  if (!rng->owned) return invalid("lbc_rng_reseed: a callback's generator belongs to the library");
  rng->stream->reseed(seed);
  return LBC_OK;
}

LBC_API int lbc_rng_uniform(lbc_rng* rng, double* out) {
  if (!rng || !out) return invalid("lbc_rng_uniform: rng or out is NULL");
  *out = rng->stream->uniform();
  return LBC_OK;
}

LBC_API int lbc_rng_normal(lbc_rng* rng, double* out) {
  if (!rng || !out) return invalid("lbc_rng_normal: rng or out is NULL");
  *out = rng->stream->normal();
  return LBC_OK;
}

LBC_API int lbc_rng_uint64(lbc_rng* rng, uint64_t* out) {
  if (!rng || !out) return invalid("lbc_rng_uint64: rng or out is NULL");
  *out = rng->stream->next_u64();
  return LBC_OK;
}

LBC_API int lbc_rng_integer(lbc_rng* rng, int64_t lo, int64_t hi, int64_t* out) {
  if (!rng || !out) return invalid("lbc_rng_integer: rng or out is NULL");
  if (lo > hi) return invalid("lbc_rng_integer: lo > hi");
  // Unsigned arithmetic: hi - lo may not fit an int64_t. For every range that
  // Rng::integer takes this is the same draw.
  const std::uint64_t span = static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo);
  const std::uint64_t offset =
      span == UINT64_MAX ? rng->stream->next_u64() : rng->stream->below(span + 1);
  *out = static_cast<std::int64_t>(static_cast<std::uint64_t>(lo) + offset);
  return LBC_OK;
}

LBC_API uint64_t lbc_derive_seed(uint64_t seed, uint64_t index) {
  return labecop::derive_seed(seed, index);
}

}  // extern "C"
