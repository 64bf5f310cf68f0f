"""Means and Student-t intervals from per-run returns, without scipy.

The t quantile inverts the t distribution's CDF, written with the regularised incomplete
beta function I_x(a, b) (Abramowitz & Stegun 26.7.1): for t > 0 and ν degrees of freedom,
P(T ≤ t) = 1 − I_{ν/(ν+t²)}(ν/2, 1/2) / 2. I_x is evaluated by Lentz's continued fraction
(Press et al., Numerical Recipes, §6.4), the quantile by bisection on the CDF.
"""
from __future__ import annotations  # "float | None" below on Python 3.9

import math
from dataclasses import dataclass


def _beta_continued_fraction(a, b, x):
    tiny, eps = 1e-300, 1e-15
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 500):
        for numerator in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                          -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1.0 + numerator * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + numerator / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < eps:
            break
    return h


def regularised_incomplete_beta(a, b, x):
    """I_x(a, b) for a, b > 0 and 0 ≤ x ≤ 1."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    log_front = (math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) +
                 b * math.log1p(-x))
    # The continued fraction converges fast only below the mean; use the symmetry above it.
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(log_front) * _beta_continued_fraction(a, b, x) / a
    return 1.0 - math.exp(log_front) * _beta_continued_fraction(b, a, 1.0 - x) / b


def t_cdf(t, dof):
    """P(T ≤ t) for Student's t with dof degrees of freedom."""
    tail = 0.5 * regularised_incomplete_beta(dof / 2.0, 0.5, dof / (dof + t * t))
    return 1.0 - tail if t > 0 else tail


def t_quantile(probability, dof):
    """The t with P(T ≤ t) = probability, to about 1e-12 relative."""
    if not 0.0 < probability < 1.0:
        raise ValueError(f"t_quantile: probability {probability} is outside (0, 1)")
    if dof <= 0:
        raise ValueError(f"t_quantile: degrees of freedom {dof} must be positive")
    if probability < 0.5:
        return -t_quantile(1.0 - probability, dof)
    low, high = 0.0, 1.0
    while t_cdf(high, dof) < probability:
        low, high = high, high * 2.0
    for _ in range(200):
        middle = 0.5 * (low + high)
        if t_cdf(middle, dof) < probability:
            low = middle
        else:
            high = middle
        if high - low <= 1e-13 * max(1.0, high):
            break
    return 0.5 * (low + high)


@dataclass(frozen=True)
class MeanInterval:
    """The mean of n values with its standard error and two-sided Student-t interval
    mean ± half_width (None with fewer than two values)."""
    n: int
    mean: float
    std: float | None
    standard_error: float | None
    half_width: float | None
    level: float

    @property
    def low(self):
        return None if self.half_width is None else self.mean - self.half_width

    @property
    def high(self):
        return None if self.half_width is None else self.mean + self.half_width


def mean_interval(values, level=0.95):
    """Mean, sample standard deviation, standard error and the t interval at level."""
    values = [float(v) for v in values]
    n = len(values)
    if n == 0:
        raise ValueError("mean_interval: no values")
    mean = math.fsum(values) / n
    if n < 2:
        return MeanInterval(n, mean, None, None, None, level)
    std = math.sqrt(math.fsum((v - mean) ** 2 for v in values) / (n - 1))
    standard_error = std / math.sqrt(n)
    half_width = t_quantile(0.5 + level / 2.0, n - 1) * standard_error
    return MeanInterval(n, mean, std, standard_error, half_width, level)
