// LABECOP's hot loops over the classes of one trie node (docs/labecop.md §Kernels).
//
// Each kernel exists twice, for AVX2 and for baseline x86-64 (SSE2), chosen once
// at run time from the CPU (or the LABECOP_SIMD environment variable). Both are
// compiled from the same source without FMA contraction and sum in the same
// fixed order of four lanes, so they return bit-identical results.
#pragma once

#include <cstddef>
#include <cstdint>

namespace labecop::kernels {

enum class Isa { portable, avx2 };

// The path in use; LABECOP_SIMD=sse2 (or portable) forces the baseline path.
Isa active_isa();
// For tests and benchmarks: force a path (avx2 only if the CPU has it). Returns the path set.
Isa set_isa(Isa isa);

// out[k] = parent_logw[parent[k]] + log N(o; mean_k, sd_k), from the cached
// prediction of class k (stride 2·obs_dim + 1: means, 1/sd, -Σ ln sd - d/2 ln 2π).
// Returns max_k out[k] (-inf if n = 0 or every entry is -inf).
double gather_gaussian_logw(const double* parent_logw, const std::uint32_t* parent,
                            const double* pred, std::size_t obs_dim, const double* o, std::size_t n,
                            double* out);
// out[k] = parent_logw[parent[k]] + (log_z ? log_z[k] : 0). Returns the maximum.
double gather_add_logw(const double* parent_logw, const std::uint32_t* parent, const double* log_z,
                       std::size_t n, double* out);

struct WeightTotals {
  double wtot = 0.0;   // Σ w_k · count_k
  double nplus = 0.0;  // Σ over classes with finite log-weight of count_k (- ended_k if given)
};
// w[k] = exp(logw[k] - shift) (see exp_no_denormal), with the totals of the belief.
WeightTotals exp_weights(const double* logw, double shift, const double* count, const double* ended,
                         std::size_t n, double* w);

// Σ_k w[parent[k]] · count[k] and Σ_k w[parent[k]] · value_sum[k]: one action's W(b, a)
// and Σ w · V over the classes of the child node.
void action_sums(const double* w, const std::uint32_t* parent, const double* count,
                 const double* value_sum, std::size_t n, double& wsum, double& ssum);

// exp(x) to within 2 ulp, branch-free; exactly 0 for x < kExpFloor (and for -inf),
// so no result is ever subnormal.
inline constexpr double kExpFloor = -708.0;
void exp_no_denormal(const double* x, std::size_t n, double* out);

}  // namespace labecop::kernels
