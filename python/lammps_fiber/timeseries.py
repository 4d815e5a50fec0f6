# SPDX-License-Identifier: GPL-2.0-only
"""Time averages of sampled run output: block-error estimates of a time mean
and a steady-state detector (numpy only).

The paper averages the stress "over all configurations that were saved after
steady state was reached", for at least 500 strain units of steady state
(Switzer & Klingenberg 2003, Sec. II). Samples of a run are correlated, so
the error of their mean is not sigma/sqrt(n):

* block_error(): standard error from a fixed number of block means;
* blocking_error(): the blocking method of Flyvbjerg & Petersen
  (J. Chem. Phys. 91, 461, 1989): the series is halved into pair means
  level by level, and the error is read at the optimal block length of Lee,
  Needs & Drummond (Phys. Rev. E 83, 066706, 2011), the first level with
  B^3 > 2 n (s_B/s_1)^4 (B the block length, s_B the error estimate at that
  level, n the samples);
* steady_state(): MSER-5 truncation (White, Simulation 69, 323, 1997): the
  start d (in batches of 5 samples, d up to half the series) that minimises
  the squared standard error of the remaining mean, var(x[d:]) / (n - d); a
  minimum at the half-way limit means no steady state was found.
"""

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["block_means", "block_error", "BlockingResult", "blocking_error", "steady_state",
           "TimeAverage", "time_average", "merge_parts"]


def block_means(x, nblocks):
    """Means of nblocks consecutive blocks of x (the last samples that do not
    fill a block are dropped, so all blocks have equal length)."""
    x = np.asarray(x, dtype=float)
    m = len(x) // int(nblocks)
    if m < 1:
        raise ValueError(f"{len(x)} samples do not fill {nblocks} blocks")
    return x[:m * nblocks].reshape(nblocks, m).mean(axis=1)


def block_error(x, nblocks=10):
    """Standard error of the mean of x from nblocks block means (valid when a
    block is much longer than the correlation time)."""
    b = block_means(x, nblocks)
    return float(b.std(ddof=1) / math.sqrt(len(b)))


@dataclass
class BlockingResult:
    """error: standard error of the mean; level: halvings applied (block
    length 2**level); blocks: blocks at that level; converged: whether the
    optimal-block criterion was met (else error is the estimate at the last
    level with at least min_blocks blocks, a lower bound if the correlation
    time is not resolved); errors: the estimate at every level."""
    error: float
    level: int
    blocks: int
    converged: bool
    errors: np.ndarray


def blocking_error(x, min_blocks=4):
    """Flyvbjerg-Petersen blocking with the optimal level of Lee et al. (2011)."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    if n < 2 * min_blocks:
        raise ValueError(f"{n} samples are too few for blocking (need {2 * min_blocks})")
    errs, sizes = [], []
    y = x.copy()
    while len(y) >= min_blocks:
        m = len(y)
        errs.append(math.sqrt(y.var(ddof=1) / m))
        sizes.append(m)
        y = 0.5 * (y[0:m - m % 2:2] + y[1:m - m % 2:2])
    errs = np.array(errs)
    s1 = errs[0]
    for k, e in enumerate(errs):
        if s1 == 0.0 or (2.0 ** k) ** 3 > 2.0 * n * (e / s1) ** 4:
            return BlockingResult(float(e), k, sizes[k], True, errs)
    k = len(errs) - 1
    return BlockingResult(float(errs[k]), k, sizes[k], False, errs)


def steady_state(x, batch=5):
    """MSER-5: (start index, steady). start is the first sample of the
    steady part; steady is False when the truncation that minimises the
    standard error lies at the half-way limit of the search (the series is
    still drifting)."""
    x = np.asarray(x, dtype=float)
    nb = len(x) // batch
    if nb < 4:
        raise ValueError(f"{len(x)} samples are too few for MSER-{batch}")
    b = x[:nb * batch].reshape(nb, batch).mean(axis=1)
    # the search stops at half the series: near the end var/(n - d) of the
    # few remaining batches can be small by chance (MSER's known end effect)
    half = nb // 2
    best, best_d = math.inf, 0
    for d in range(half + 1):
        rest = b[d:]
        v = rest.var() / len(rest)
        if v < best:
            best, best_d = v, d
    return best_d * batch, best_d < half


@dataclass
class TimeAverage:
    """mean and its standard error (blocking_error) over samples [start, end);
    t0: the first strain of the window; steady: the MSER start lies before
    the window; ss_start: that start (strain); error_converged: the blocking
    criterion was met."""
    mean: float
    error: float
    t0: float
    t1: float
    samples: int
    ss_start: float
    steady: bool
    error_converged: bool


def time_average(t, x, window_from=1.0 / 3.0, detect=None):
    """Average x(t) over t >= max(window_from * t_end, MSER start of detect).

    detect: the series that decides the steady state (default x itself), so
    that several quantities of one run share one window. Returns TimeAverage;
    steady is False if the steady state starts after the window's start (the
    window then begins at the detected start, as long as it leaves a quarter
    of the run)."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    det = x if detect is None else np.asarray(detect, dtype=float)
    start, found = steady_state(det)
    t_ss = float(t[start])
    t_lo = window_from * float(t[-1])
    t0 = max(t_lo, min(t_ss, 0.75 * float(t[-1])))
    sel = t >= t0 - 1e-9 * max(abs(float(t[-1])), 1.0)     # samples on the window's edge belong to it
    xs = x[sel]
    br = blocking_error(xs) if len(xs) >= 8 else None
    return TimeAverage(float(xs.mean()), float(br.error) if br else float("nan"), float(t[sel][0]),
                       float(t[-1]), int(sel.sum()), t_ss, bool(found and t_ss <= t0 + 1e-12),
                       bool(br.converged) if br else False)


def merge_parts(parts):
    """Join the sample tables (2-D arrays, column 0 the step) of the parts of a
    run continued from restart files: a part that starts at step s replaces
    every row of the earlier parts at steps > s (those were written after the
    restart it continues from). Its first row, at step s itself, is kept only
    when the earlier parts lack step s: the earlier row was sampled during
    the step that wrote the restart, as in an uninterrupted run, while the
    continued part samples step s again from its set-up, which under a
    multi-stage integrator (heun) is not the same evaluation."""
    out = None
    for p in parts:
        p = np.asarray(p, dtype=float)
        if p.size == 0:
            continue
        p = p.reshape(len(p), -1)
        if out is None:
            out = p
            continue
        s = p[0, 0]
        if np.any(out[:, 0] == s):
            out = np.vstack([out[out[:, 0] <= s], p[p[:, 0] > s]])
        else:
            out = np.vstack([out[out[:, 0] < s], p])
    if out is None:
        return np.empty((0, 0))
    return out
