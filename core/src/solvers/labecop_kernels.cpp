#include "labecop_kernels.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string_view>

namespace labecop::kernels {

namespace {

#define LBC_NS portable
#define LBC_ATTR
#include "labecop_kernels_body.inc"
#undef LBC_NS
#undef LBC_ATTR

#if defined(__x86_64__) || defined(__i386__)
#define LABECOP_KERNELS_AVX2 1
#define LBC_NS avx2
#define LBC_ATTR __attribute__((target("avx2")))
#include "labecop_kernels_body.inc"
#undef LBC_NS
#undef LBC_ATTR
#endif

struct Table {
  Isa isa;
  decltype(&portable::gather_gaussian_logw) gather_gaussian_logw;
  decltype(&portable::gather_add_logw) gather_add_logw;
  decltype(&portable::action_sums) action_sums;
  decltype(&portable::ended_sums) ended_sums;
  decltype(&portable::exp_no_denormal) exp_no_denormal;
  decltype(&portable::exp_weights) exp_weights;
  decltype(&portable::weighted_sums) weighted_sums;
};

constexpr Table kPortable{
    Isa::portable,         portable::gather_gaussian_logw, portable::gather_add_logw,
    portable::action_sums, portable::ended_sums,           portable::exp_no_denormal,
    portable::exp_weights, portable::weighted_sums};
#ifdef LABECOP_KERNELS_AVX2
constexpr Table kAvx2{Isa::avx2,         avx2::gather_gaussian_logw, avx2::gather_add_logw,
                      avx2::action_sums, avx2::ended_sums,           avx2::exp_no_denormal,
                      avx2::exp_weights, avx2::weighted_sums};
#endif

bool cpu_has_avx2() {
#ifdef LABECOP_KERNELS_AVX2
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

const Table* table_for(Isa isa) {
#ifdef LABECOP_KERNELS_AVX2
  if (isa == Isa::avx2 && cpu_has_avx2()) return &kAvx2;
#endif
  (void)isa;
  return &kPortable;
}

std::atomic<const Table*>& current() {
  static std::atomic<const Table*> table = [] {
    const char* forced = std::getenv("LABECOP_SIMD");
    const bool portable_only =
        forced && (std::string_view(forced) == "sse2" || std::string_view(forced) == "portable");
    return table_for(portable_only ? Isa::portable : Isa::avx2);
  }();
  return table;
}

const Table& table() { return *current().load(std::memory_order_relaxed); }

}  // namespace

Isa active_isa() { return table().isa; }

Isa set_isa(Isa isa) {
  current().store(table_for(isa), std::memory_order_relaxed);
  return active_isa();
}

double gather_gaussian_logw(const double* parent_logw, const std::uint32_t* parent,
                            const double* pred, std::size_t obs_dim, const double* o, std::size_t n,
                            double* out) {
  return table().gather_gaussian_logw(parent_logw, parent, pred, obs_dim, o, n, out);
}

double gather_add_logw(const double* parent_logw, const std::uint32_t* parent, const double* log_z,
                       std::size_t n, double* out) {
  return table().gather_add_logw(parent_logw, parent, log_z, n, out);
}

ClassSums action_sums(const double* logw, double shift, const std::uint32_t* parent,
                      const double* count, const double* value_sum, std::size_t n) {
  return table().action_sums(logw, shift, parent, count, value_sum, n);
}

ClassSums ended_sums(const double* logw, double shift, const std::uint32_t* cls,
                     const double* ended, std::size_t n) {
  return table().ended_sums(logw, shift, cls, ended, n);
}

void exp_weights(const double* logw, double shift, std::size_t n, double* w) {
  table().exp_weights(logw, shift, n, w);
}

ClassSums weighted_sums(const double* w, const std::uint32_t* parent, const double* count,
                        const double* value_sum, std::size_t n) {
  return table().weighted_sums(w, parent, count, value_sum, n);
}

void exp_no_denormal(const double* x, std::size_t n, double* out) {
  table().exp_no_denormal(x, n, out);
}

}  // namespace labecop::kernels
