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

// The cached Gaussian predictions of a node's classes, in blocks of kPredLanes classes
// (docs/labecop.md §Kernels): per block, obs_dim rows of kPredLanes means, obs_dim rows of
// 1/sd, one row of -Σ ln sd - d/2 ln 2π. The lanes of the last block past the last class
// hold finite padding (0), so a kernel may read whole blocks.
inline constexpr std::size_t kPredLanes = 4;
inline constexpr std::size_t pred_block(std::size_t obs_dim) {
  return kPredLanes * (2 * obs_dim + 1);
}

// out[k] = parent_logw[parent[k]] + log N(o; mean_k, sd_k) from the cached predictions.
// Returns max_k out[k] (-inf if n = 0 or every entry is -inf).
double gather_gaussian_logw(const double* parent_logw, const std::uint32_t* parent,
                            const double* pred, std::size_t obs_dim, const double* o, std::size_t n,
                            double* out);
// out[k] = parent_logw[parent[k]] + (log_z ? log_z[k] : 0). Returns the maximum.
double gather_add_logw(const double* parent_logw, const std::uint32_t* parent, const double* log_z,
                       std::size_t n, double* out);

struct ClassSums {
  double wsum = 0.0;    // Σ w · count
  double ssum = 0.0;    // Σ w · value_sum
  double finite = 0.0;  // Σ count over entries with finite log-weight
};
// One action's W(b, a), Σ w·V and its share of N+, over the classes k of the child node:
// w = exp(logw[parent[k]] - shift) (see exp_no_denormal; shift -inf counts as 0), counted
// count[k] times (count null: once each). One pass, no weight buffer.
ClassSums action_sums(const double* logw, double shift, const std::uint32_t* parent,
                      const double* count, const double* value_sum, std::size_t n);
// The same in two passes, for nodes whose children hold more classes than the node (so
// one exp per class of the node is cheaper): w[k] = exp(logw[k] - shift), or -0 where
// logw[k] = -inf (the sign tells "no weight" from "underflowed" apart); then the sums
// over a child's classes from w. Bit-identical to action_sums.
void exp_weights(const double* logw, double shift, std::size_t n, double* w);
ClassSums weighted_sums(const double* w, const std::uint32_t* parent, const double* count,
                        const double* value_sum, std::size_t n);
// The same for the episodes that end at the node: over the classes cls[k], counted
// ended[cls[k]] times (ssum is 0).
ClassSums ended_sums(const double* logw, double shift, const std::uint32_t* cls,
                     const double* ended, std::size_t n);

// exp(x) to within 2 ulp, branch-free; exactly 0 for x < kExpFloor (and for -inf),
// so no result is ever subnormal.
inline constexpr double kExpFloor = -708.0;
void exp_no_denormal(const double* x, std::size_t n, double* out);

}  // namespace labecop::kernels
