// The body of LABECOP's kernels (labecop_kernels.hpp), included once per
// instruction set by labecop_kernels.cpp with LBC_NS (namespace) and LBC_ATTR
// (the target attribute) defined. Four-lane vectors of the compiler's vector
// extension: AVX2 maps one to a register, SSE2 to two.
namespace LBC_NS {

typedef double v4d __attribute__((vector_size(32)));
typedef long long v4i __attribute__((vector_size(32)));

constexpr double kNegInfinity = -std::numeric_limits<double>::infinity();

LBC_ATTR inline v4d splat(double x) { return v4d{x, x, x, x}; }
LBC_ATTR inline v4d load(const double* p) {
  v4d v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
// Lanes are built with initialisers, never through a stack array: a 32-byte
// load of four 8-byte stores defeats store forwarding and costs ~15 cycles.
// Lane l of a chunk is p[l · stride] when l < len, else `pad`.
LBC_ATTR inline v4d load_strided(const double* p, std::size_t stride, std::size_t len, double pad) {
  if (len == 4) return v4d{p[0], p[stride], p[2 * stride], p[3 * stride]};
  return v4d{p[0], len > 1 ? p[stride] : pad, len > 2 ? p[2 * stride] : pad, pad};
}
LBC_ATTR inline v4d load_partial(const double* p, std::size_t len, double pad) {
  if (len == 4) return load(p);
  return load_strided(p, 1, len, pad);
}
LBC_ATTR inline void store_partial(double* p, v4d v, std::size_t len) {
  if (len == 4) {
    std::memcpy(p, &v, sizeof v);
    return;
  }
  for (std::size_t l = 0; l < len; ++l) p[l] = v[l];
}
LBC_ATTR inline v4d gather(const double* base, const std::uint32_t* index, std::size_t len,
                           double pad) {
  if (len == 4) return v4d{base[index[0]], base[index[1]], base[index[2]], base[index[3]]};
  return v4d{base[index[0]], len > 1 ? base[index[1]] : pad, len > 2 ? base[index[2]] : pad, pad};
}
LBC_ATTR inline v4d select(v4i mask, v4d a, v4d b) {
  return (v4d)((mask & (v4i)a) | (~mask & (v4i)b));
}
LBC_ATTR inline v4d vmax(v4d a, v4d b) { return select((v4i)(a > b), a, b); }
LBC_ATTR inline double hmax(v4d v) { return std::max(std::max(v[0], v[1]), std::max(v[2], v[3])); }
LBC_ATTR inline double hsum(v4d v) { return (v[0] + v[1]) + (v[2] + v[3]); }

// exp by range reduction x = n ln 2 + r, |r| <= ln 2 / 2, and the Taylor
// polynomial of degree 13 (truncation error < 1e-17), then 2^n from the
// exponent bits. n = round(x / ln 2) comes from the bits of x / ln 2 + 1.5·2^52.
LBC_ATTR inline v4d vexp(v4d x) {
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93145751953125e-1;  // ln 2 in 22 bits: n · kLn2Hi is exact
  constexpr double kLn2Lo = 1.42860682030941723212e-6;
  constexpr double kShifter = 6755399441055744.0;  // 1.5 · 2^52
  const v4i below = (v4i)(x < kExpFloor);          // -inf too
  x = select(below, splat(kExpFloor), x);
  const v4d t = x * kLog2e + kShifter;
  const v4d n = t - kShifter;
  const v4d r = (x - n * kLn2Hi) - n * kLn2Lo;
  // Estrin's scheme: a dependency chain of 5 multiply-adds instead of Horner's 13.
  const v4d r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const v4d q0 = (1.0 + r) + r2 * (0.5 + r * (1.0 / 6.0));
  const v4d q1 = (1.0 / 24.0 + r * (1.0 / 120.0)) + r2 * (1.0 / 720.0 + r * (1.0 / 5040.0));
  const v4d q2 =
      (1.0 / 40320.0 + r * (1.0 / 362880.0)) + r2 * (1.0 / 3628800.0 + r * (1.0 / 39916800.0));
  const v4d q3 = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
  const v4d p = (q0 + r4 * q1) + r8 * (q2 + r4 * q3);
  const v4i exponent = ((v4i)t - (v4i)splat(kShifter) + 1023) << 52;
  return select(below, splat(0.0), p * (v4d)exponent);
}

#define LBC_INLINE LBC_ATTR __attribute__((always_inline)) inline

// One block of four classes (len < 4 only for the last): kDim = obs_dim, or 0 if not fixed.
template <std::size_t kDim>
LBC_INLINE v4d gaussian_block(const double* parent_logw, const std::uint32_t* parent,
                              const double* p, std::size_t obs_dim, const double* o,
                              std::size_t len) {
  const std::size_t d = kDim ? kDim : obs_dim;
  v4d q = splat(0.0);
  for (std::size_t k = 0; k < d; ++k) {
    const v4d z = (o[k] - load(p + 4 * k)) * load(p + 4 * (d + k));
    q = q + z * z;
  }
  // Lanes past n are padding (finite, see kernels.hpp) and get -inf from the gather.
  return gather(parent_logw, parent, len, kNegInfinity) + (load(p + 8 * d) - 0.5 * q);
}

template <std::size_t kDim>
LBC_INLINE double gaussian_loop(const double* parent_logw, const std::uint32_t* parent,
                                const double* pred, std::size_t obs_dim, const double* o,
                                std::size_t n, double* out) {
  // Blocks of four classes: obs_dim vectors of means, obs_dim of 1/sd, one of log-norms.
  const std::size_t block = 4 * (2 * (kDim ? kDim : obs_dim) + 1);
  v4d top = splat(kNegInfinity);
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const v4d lw =
        gaussian_block<kDim>(parent_logw, parent + i, pred + (i / 4) * block, obs_dim, o, 4);
    top = vmax(top, lw);
    store_partial(out + i, lw, 4);
  }
  if (i < n) {
    const v4d lw =
        gaussian_block<kDim>(parent_logw, parent + i, pred + (i / 4) * block, obs_dim, o, n - i);
    top = vmax(top, lw);
    store_partial(out + i, lw, n - i);
  }
  return hmax(top);
}

LBC_ATTR double gather_gaussian_logw(const double* parent_logw, const std::uint32_t* parent,
                                     const double* pred, std::size_t obs_dim, const double* o,
                                     std::size_t n, double* out) {
  if (obs_dim == 1) return gaussian_loop<1>(parent_logw, parent, pred, 1, o, n, out);
  if (obs_dim == 2) return gaussian_loop<2>(parent_logw, parent, pred, 2, o, n, out);
  return gaussian_loop<0>(parent_logw, parent, pred, obs_dim, o, n, out);
}

LBC_ATTR double gather_add_logw(const double* parent_logw, const std::uint32_t* parent,
                                const double* log_z, std::size_t n, double* out) {
  v4d top = splat(kNegInfinity);
  for (std::size_t i = 0; i < n; i += 4) {
    const std::size_t len = std::min<std::size_t>(4, n - i);
    v4d lw = gather(parent_logw, parent + i, len, kNegInfinity);
    if (log_z) lw = lw + load_partial(log_z + i, len, 0.0);
    top = vmax(top, lw);
    store_partial(out + i, lw, len);
  }
  return hmax(top);
}

// One block of action_sums / weighted_sums; kUnit: every count is 1, so it is not read.
// w · 1 = w and Σ 1 over finite entries equal the sums with the counts exactly.
struct Acc {
  v4d ws, ss, nf;
};
template <bool kUnit>
LBC_INLINE void sums_block(Acc& acc, v4d wp, v4i finite, const double* count,
                           const double* value_sum, std::size_t len) {
  if constexpr (kUnit) {
    acc.ws = acc.ws + wp;
    acc.nf = acc.nf + (v4d)(finite & (v4i)splat(1.0));
  } else {
    const v4d c = load_partial(count, len, 0.0);
    acc.ws = acc.ws + wp * c;
    acc.nf = acc.nf + select(finite, c, splat(0.0));
  }
  acc.ss = acc.ss + wp * load_partial(value_sum, len, 0.0);
}

template <bool kUnit>
LBC_INLINE void action_block(Acc& acc, const double* logw, double s, const std::uint32_t* parent,
                             const double* count, const double* value_sum, std::size_t len) {
  const v4d lw = gather(logw, parent, len, kNegInfinity);
  sums_block<kUnit>(acc, vexp(lw - s), (v4i)(lw > kNegInfinity), count, value_sum, len);
}

template <bool kUnit>
LBC_ATTR ClassSums action_sums_loop(const double* logw, double s, const std::uint32_t* parent,
                                    const double* count, const double* value_sum, std::size_t n) {
  Acc acc{splat(0.0), splat(0.0), splat(0.0)};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    action_block<kUnit>(acc, logw, s, parent + i, count + (kUnit ? 0 : i), value_sum + i, 4);
  if (i < n)
    action_block<kUnit>(acc, logw, s, parent + i, count + (kUnit ? 0 : i), value_sum + i, n - i);
  return {hsum(acc.ws), hsum(acc.ss), hsum(acc.nf)};
}

LBC_ATTR ClassSums action_sums(const double* logw, double shift, const std::uint32_t* parent,
                               const double* count, const double* value_sum, std::size_t n) {
  const double s = shift == kNegInfinity ? 0.0 : shift;
  return count ? action_sums_loop<false>(logw, s, parent, count, value_sum, n)
               : action_sums_loop<true>(logw, s, parent, nullptr, value_sum, n);
}

LBC_INLINE void exp_weights_block(const double* logw, double s, double* w, std::size_t len) {
  const v4d lw = load_partial(logw, len, kNegInfinity);
  // -0 marks -inf: adding ±0 to a sum that is never -0 leaves it unchanged.
  store_partial(w, select((v4i)(lw > kNegInfinity), vexp(lw - s), splat(-0.0)), len);
}

LBC_ATTR void exp_weights(const double* logw, double shift, std::size_t n, double* w) {
  const double s = shift == kNegInfinity ? 0.0 : shift;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) exp_weights_block(logw + i, s, w + i, 4);
  if (i < n) exp_weights_block(logw + i, s, w + i, n - i);
}

template <bool kUnit>
LBC_INLINE void weighted_block(Acc& acc, const double* w, const std::uint32_t* parent,
                               const double* count, const double* value_sum, std::size_t len) {
  const v4d wp = gather(w, parent, len, -0.0);
  sums_block<kUnit>(acc, wp, ~((v4i)wp >> 63), count, value_sum, len);  // sign bit clear
}

template <bool kUnit>
LBC_ATTR ClassSums weighted_sums_loop(const double* w, const std::uint32_t* parent,
                                      const double* count, const double* value_sum, std::size_t n) {
  Acc acc{splat(0.0), splat(0.0), splat(0.0)};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    weighted_block<kUnit>(acc, w, parent + i, count + (kUnit ? 0 : i), value_sum + i, 4);
  if (i < n)
    weighted_block<kUnit>(acc, w, parent + i, count + (kUnit ? 0 : i), value_sum + i, n - i);
  return {hsum(acc.ws), hsum(acc.ss), hsum(acc.nf)};
}

LBC_ATTR ClassSums weighted_sums(const double* w, const std::uint32_t* parent, const double* count,
                                 const double* value_sum, std::size_t n) {
  return count ? weighted_sums_loop<false>(w, parent, count, value_sum, n)
               : weighted_sums_loop<true>(w, parent, nullptr, value_sum, n);
}

LBC_ATTR ClassSums ended_sums(const double* logw, double shift, const std::uint32_t* cls,
                              const double* ended, std::size_t n) {
  const double s = shift == kNegInfinity ? 0.0 : shift;
  v4d ws = splat(0.0), nf = splat(0.0);
  for (std::size_t i = 0; i < n; i += 4) {
    const std::size_t len = std::min<std::size_t>(4, n - i);
    const v4d lw = gather(logw, cls + i, len, kNegInfinity);
    const v4d wp = vexp(lw - s);
    const v4d e = gather(ended, cls + i, len, 0.0);
    ws = ws + wp * e;
    nf = nf + select((v4i)(lw > kNegInfinity), e, splat(0.0));
  }
  return {hsum(ws), 0.0, hsum(nf)};
}

LBC_ATTR void exp_no_denormal(const double* x, std::size_t n, double* out) {
  for (std::size_t i = 0; i < n; i += 4) {
    const std::size_t len = std::min<std::size_t>(4, n - i);
    store_partial(out + i, vexp(load_partial(x + i, len, kNegInfinity)), len);
  }
}

}  // namespace LBC_NS

#undef LBC_INLINE
