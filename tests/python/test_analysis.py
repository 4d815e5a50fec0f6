#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Tests of the suspension analysis of lammps_fiber.analysis (modules
structure, timeseries, fits) against cases with a known answer. A plain
script (no LAMMPS needed):

    PYTHONPATH=<repo>/python /usr/bin/python3 tests/python/test_analysis.py

Every random case uses a fixed seed, so the outcome is deterministic; the
tolerances are several standard errors of the quantity tested (stated at
each check), so a correct implementation passes with any seed but for rare
fluctuations, and a wrong normalisation or error formula fails.
"""

import itertools
import math
import os

from harness import TMP, check, main, test

import numpy as np

from lammps_fiber import analysis


def uniform_frame(rng, n, H):
    """n independent uniform points in the cell H."""
    return rng.random((n, 3)) @ np.asarray(H).T


# ---------------------------------------------------------------------------
# g(r)
# ---------------------------------------------------------------------------

@test
def test_pair_distances_against_brute_force():
    # the most skewed cell fix deform ... flip yes produces (xz = lx/2), and
    # an unflipped one (xz = 1.3 lx): every image within r_max found once
    rng = np.random.default_rng(11)
    for xz in (0.5, 1.3):
        H = analysis.box_matrix((10.0, 9.0, 8.0), (0.0, 10.0 * xz, 0.0))
        x = uniform_frame(rng, 30, H)
        r_max = 0.95 * analysis.perpendicular_widths(H).min()
        d = np.sort(analysis.pair_distances(x, H, r_max))
        ref = []
        for i, j in itertools.combinations(range(len(x)), 2):
            for s in itertools.product(range(-3, 4), repeat=3):
                v = x[i] - x[j] + H @ np.array(s, dtype=float)
                r = np.linalg.norm(v)
                if r < r_max:
                    ref.append(r)
        ref = np.sort(ref)
        check(f"pair distances in a cell with xz = {xz:g} lx equal brute force over 7^3 images",
              len(d) == len(ref) and np.allclose(d, ref, rtol=0, atol=1e-12),
              f"{len(d)} vs {len(ref)} pairs")


@test
def test_sheared_box_and_refusal():
    H = analysis.sheared_box((20.0, 20.0, 20.0), 0.37)
    check("sheared_box: xz = strain lz", abs(H[0, 2] - 7.4) < 1e-12, str(H[0, 2]))
    H2 = analysis.sheared_box((20.0, 20.0, 20.0), 1.37)     # flipped: same lattice
    check("sheared_box reduces the tilt into [-lx/2, lx/2] (flip)", abs(H2[0, 2] - 7.4) < 1e-12,
          str(H2[0, 2]))
    try:
        analysis.pair_distances(np.zeros((2, 3)), H, 25.0)
        ok = False
    except ValueError as exc:
        ok = "smallest cell width" in str(exc)
    check("pair_distances refuses r_max beyond the cell width", ok)


@test
def test_ideal_gas_g_is_one():
    # independent uniform centres in a sheared cell: g = 1 in every shell
    # within its error; chi^2 over the bins is that of pure noise
    rng = np.random.default_rng(3)
    H = analysis.sheared_box((20.0, 20.0, 20.0), 0.37)
    edges = np.linspace(0.0, 0.45 * analysis.perpendicular_widths(H).min(), 31)
    frames = [uniform_frame(rng, 120, H) for _ in range(200)]
    r, g, err = analysis.pair_distribution(frames, H, edges)
    z = (g - 1.0) / err
    chi2 = float(np.sum(z * z)) / len(z)
    check("ideal gas: every bin |g - 1| < 4 sigma (200 frames of 120 centres, 30 bins)",
          np.all(np.abs(z) < 4.0), f"max |z| = {np.abs(z).max():.2f}")
    # chi^2/30 has standard deviation sqrt(2/30) = 0.26: [0.4, 1.8] is ~3 sigma
    check("ideal gas: chi^2 per bin consistent with noise (0.4 .. 1.8)", 0.4 < chi2 < 1.8,
          f"{chi2:.2f}")
    # one frame: the Poisson branch of the error
    r1, g1, e1 = analysis.pair_distribution([uniform_frame(rng, 2000, H)], H, edges[::3])
    z1 = (g1 - 1.0) / e1
    check("ideal gas, one frame of 2000 centres: |g - 1| < 4 Poisson sigma in every bin",
          np.all(np.abs(z1) < 4.0), f"max |z| = {np.abs(z1).max():.2f}")
    pd = analysis.PairDistribution(edges)
    for x in frames[:20]:
        pd.add(x, H)
    counted = np.array(pd.counts).sum() / 2.0
    expected = pd.expected_pairs().sum()
    check("ideal gas: pairs counted = ideal-gas expectation within 3 Poisson sigma",
          abs(counted - expected) < 3.0 * math.sqrt(expected), f"{counted:.0f} vs {expected:.1f}")
    gf, ef = analysis.floc_g(frames, H, fiber_length=10.0)
    check("ideal gas is not flocculated (g(0.01 L) < 3)",
          not analysis.is_flocculated(gf), f"g(0.01 L) = {gf:.2f} +- {ef:.2f}")


@test
def test_dimers_give_the_known_excess():
    # N/2 rigid dimers of separation d0 = 0.011 L placed uniformly: within
    # r < 0.02 L each centre has its partner plus the ideal-gas (N-2)/V shell,
    # so g(0.01 L) = [1 + (N-2)/V shell] / [(N-1)/V shell] exactly on average
    rng = np.random.default_rng(5)
    L = 10.0
    H = analysis.sheared_box((20.0, 20.0, 20.0), 0.8)
    n, d0 = 160, 0.011 * L
    shell = 4.0 / 3.0 * math.pi * (0.02 * L) ** 3
    V = 20.0 ** 3
    expect = (1.0 + (n - 2) / V * shell) / ((n - 1) / V * shell)
    frames = []
    for _ in range(60):
        a = uniform_frame(rng, n // 2, H)
        u = rng.normal(size=(n // 2, 3))
        u /= np.linalg.norm(u, axis=1)[:, None]
        b = a + d0 * u
        x = np.vstack([a, b])
        frac = np.linalg.solve(H, x.T).T
        frames.append((frac - np.floor(frac)) @ H.T)     # wrapped: pairs across the sheared faces
    g, err = analysis.floc_g(frames, H, fiber_length=L)
    check(f"dimers at 0.011 L: g(0.01 L) = {expect:.2f} (exact) within 4 sigma",
          abs(g - expect) < 4.0 * err, f"{g:.2f} +- {err:.2f}")
    check("dimers are flocculated by the criterion g(0.01 L) >= 3", analysis.is_flocculated(g))


@test
def test_ave_time_vector_reader():
    path = os.path.join(TMP, "com.dat")
    with open(path, "w") as fh:
        fh.write("# Time-averaged data for fix c\n# TimeStep Number-of-rows\n# Row c_com[1] c_com[2] c_com[3]\n")
        for step in (0, 100, 200):
            fh.write(f"{step} 2\n1 {step} 1 2\n2 {step + 1} 3 4\n")
        fh.write("300 2\n1 7 7 7\n")       # cut short by an interruption
    steps, data = analysis.load_ave_time_vector(path)
    check("fix ave/time vector file: full frames read, a truncated last frame dropped",
          list(steps) == [0, 100, 200] and data.shape == (3, 2, 3) and data[2, 1, 0] == 201.0,
          f"{list(steps)} {data.shape}")


# ---------------------------------------------------------------------------
# time series
# ---------------------------------------------------------------------------

def ar1(rng, n, phi, sigma=1.0):
    e = rng.normal(scale=sigma, size=n)
    x = np.empty(n)
    x[0] = e[0] / math.sqrt(1.0 - phi * phi)      # start in the stationary law
    for k in range(1, n):
        x[k] = phi * x[k - 1] + e[k]
    return x


def ar1_mean_variance(n, phi, sigma=1.0):
    """Exact variance of the mean of n samples of a stationary AR(1)."""
    var = sigma ** 2 / (1.0 - phi ** 2)
    return var / n * ((1 + phi) / (1 - phi) - 2 * phi * (1 - phi ** n) / (n * (1 - phi) ** 2))


@test
def test_blocking_error_of_ar1():
    rng = np.random.default_rng(7)
    n, phi = 2 ** 14, 0.9
    exact = ar1_mean_variance(n, phi)
    est, blk, means, conv = [], [], [], []
    for _ in range(24):
        x = ar1(rng, n, phi)
        r = analysis.blocking_error(x)
        est.append(r.error ** 2)
        conv.append(r.converged)
        blk.append(analysis.block_error(x, 16) ** 2)
        means.append(x.mean())
    # 24 series: the mean of the variance estimates has a relative standard
    # error of about sqrt(2/(24 blocks)) / sqrt(24) < 6 %; allow 20 %
    check("blocking error: mean variance of the mean of AR(1) phi 0.9 within 20 % of exact",
          abs(np.mean(est) / exact - 1.0) < 0.2, f"ratio {np.mean(est) / exact:.3f}")
    check("blocking error: the optimal-block criterion is met on every series", all(conv))
    check("16 block means: within 25 % of exact (blocks of 1024 >> correlation time 10)",
          abs(np.mean(blk) / exact - 1.0) < 0.25, f"ratio {np.mean(blk) / exact:.3f}")
    # the generator itself: the scatter of the 24 means matches the exact variance
    emp = np.var(means, ddof=1)
    check("AR(1) generator: scatter of the means matches the exact variance (0.4 .. 1.9)",
          0.4 < emp / exact < 1.9, f"ratio {emp / exact:.2f}")
    x = rng.normal(size=20000)
    r = analysis.blocking_error(x)
    check("white noise: blocking error = sigma/sqrt(n) within 10 %",
          abs(r.error * math.sqrt(len(x)) - 1.0) < 0.1, f"{r.error * math.sqrt(len(x)):.3f}")
    naive = math.sqrt(np.var(ar1(rng, n, phi), ddof=1) / n)
    check("AR(1): blocking error exceeds the naive sigma/sqrt(n) by ~sqrt(19)",
          abs(math.sqrt(np.mean(est)) / naive / math.sqrt(19.0) - 1.0) < 0.2,
          f"{math.sqrt(np.mean(est)) / naive:.2f}")


@test
def test_steady_state_detector():
    rng = np.random.default_rng(9)
    n, tau = 6000, 150.0
    t = np.arange(n, dtype=float)
    hits = []
    for _ in range(10):
        x = 3.0 + 4.0 * np.exp(-t / tau) + ar1(rng, n, 0.5, 0.5)
        start, steady = analysis.steady_state(x)
        hits.append((start, steady))
    # MSER minimises var(rest)/m. The transient adds about 16 (tau/2)
    # e^(-2d/tau)/m to var(rest), the noise about 0.2 (variance of 5-sample
    # means of this AR(1): 0.577^2 x 3/5); d/dd = 0 gives 16 e^(-2d/tau) = 0.2,
    # d = (tau/2) ln 80 = 2.2 tau. Allow 1.5 .. 4 tau for the noise of the
    # criterion (a wrong criterion, e.g. without the 1/m, cuts at 0 or n/2)
    starts = [s for s, _ in hits]
    check("MSER: relaxing series, steady state found, start 1.5 .. 4 tau (predicted 2.2 tau)",
          all(st for _, st in hits) and 1.5 * tau <= min(starts) and max(starts) <= 4 * tau,
          f"starts {starts}")
    x = ar1(rng, n, 0.5)
    start, steady = analysis.steady_state(x)
    check("MSER: stationary series steady, start in the first tenth", steady and start < n / 10,
          f"start {start}")
    x = 0.002 * t + ar1(rng, n, 0.5, 0.5)
    start, steady = analysis.steady_state(x)
    check("MSER: a drifting series (slope 12 noise sigmas over the run) is not steady",
          not steady, f"start {start}")
    # time_average of the relaxing series: the stationary mean 3 within 3 errors
    x = 3.0 + 4.0 * np.exp(-t / tau) + ar1(rng, n, 0.5, 0.5)
    ta = analysis.time_average(t, x, window_from=0.0)
    check("time_average: mean of the steady part equals the stationary level within 3 errors",
          ta.steady and abs(ta.mean - 3.0) < 3.0 * ta.error, f"{ta.mean:.4f} +- {ta.error:.4f}")


@test
def test_merge_parts():
    a = np.array([[0, 1.0], [10, 2.0], [20, 3.0], [30, 4.0]])
    b = np.array([[20, 30.0], [30, 40.0], [40, 50.0]])      # restarted from step 20
    c = np.array([[40, 500.0], [50, 600.0]])
    m = analysis.merge_parts([a, b, c])
    check("merge_parts: later parts replace the rows after their restart step and keep the "
          "sample the earlier part took at it",
          m[:, 0].tolist() == [0, 10, 20, 30, 40, 50] and m[:, 1].tolist() == [1, 2, 3, 40, 50, 600],
          str(m.tolist()))
    e = np.array([[20, 300.0], [30, 400.0], [40, 500.0]])    # restarted from step 20,
    m = analysis.merge_parts([a[:2], e])                     # whose sample is lost
    check("merge_parts: a continued part's first row fills its restart step when the earlier "
          "parts lack it", m[:, 0].tolist() == [0, 10, 20, 30, 40]
          and m[:, 1].tolist() == [1, 2, 300, 400, 500], str(m.tolist()))


# ---------------------------------------------------------------------------
# fits and conversions
# ---------------------------------------------------------------------------

@test
def test_linear_and_bingham_fits():
    x = np.array([20.0, 50.0, 100.0, 200.0, 400.0])
    y = 3.5 + 0.25 * x
    f = analysis.bingham_fit(x, y)
    check("Bingham fit through exact points: intercept and slope exact",
          abs(f.intercept - 3.5) < 1e-12 and abs(f.slope - 0.25) < 1e-14
          and f.intercept_err < 1e-10, f"{f.intercept!r} {f.slope!r}")
    rng = np.random.default_rng(13)
    sig = 0.05 * y
    fits = [analysis.linear_fit(x, y + rng.normal(scale=sig), sig) for _ in range(3000)]
    sa = np.std([q.intercept for q in fits])
    sb = np.std([q.slope for q in fits])
    # 3000 fits: the standard deviation is known to ~1.3 %; allow 6 %
    check("weighted fit: parameter errors equal the Monte Carlo scatter (6 %)",
          abs(sa / fits[0].intercept_err - 1) < 0.06 and abs(sb / fits[0].slope_err - 1) < 0.06,
          f"{sa / fits[0].intercept_err:.3f} {sb / fits[0].slope_err:.3f}")
    chi = np.mean([q.chi2 / q.dof for q in fits])
    check("weighted fit: mean chi^2/dof = 1 (within 5 %)", abs(chi - 1.0) < 0.05, f"{chi:.3f}")
    fu = [analysis.linear_fit(x, y + rng.normal(scale=1.0, size=5)) for _ in range(3000)]
    su = np.std([q.slope for q in fu])
    rms = math.sqrt(np.mean([q.slope_err ** 2 for q in fu]))
    check("unweighted fit: residual-based slope error matches the scatter (6 %)",
          abs(su / rms - 1) < 0.06, f"{su / rms:.3f}")


@test
def test_power_law_fit():
    phi = np.array([0.002, 0.003, 0.005, 0.007, 0.01])
    s0 = 2.4e6 * phi ** 2.75
    f = analysis.power_law_fit(phi, s0)
    check("power law through exact points: beta and prefactor exact",
          abs(f.beta - 2.75) < 1e-12 and abs(f.prefactor / 2.4e6 - 1) < 1e-10, f"{f.beta!r}")
    rng = np.random.default_rng(17)
    betas, errs = [], []
    for _ in range(3000):
        # lognormal scatter of 20 %: each point's error is 20 % of its value
        y = s0 * np.exp(rng.normal(scale=0.2, size=5))
        q = analysis.power_law_fit(phi, y, 0.2 * y)
        betas.append(q.beta)
        errs.append(q.beta_err)
    check("power law with 20 % errors: beta unbiased (mean within 3 standard errors)",
          abs(np.mean(betas) - 2.75) < 3 * np.std(betas) / math.sqrt(3000),
          f"{np.mean(betas):.4f}")
    check("power law: beta_err equals the Monte Carlo scatter (6 %)",
          abs(np.std(betas) / errs[0] - 1) < 0.06, f"{np.std(betas) / errs[0]:.3f}")
    f2 = analysis.power_law_fit(np.append(phi, 0.02), np.append(s0, -1.0))
    check("power law drops points with sigma_0 <= 0 and says so", f2.dropped == 1 and
          abs(f2.beta - 2.75) < 1e-12)


@test
def test_conversions_and_n1():
    # MODEL.md 1.3: eta0 gdot/E_Y = 3e-7 at r_p = 150 is S_eff = 3.2e-4
    s = float(analysis.seff_from_eta0_gdot_over_EY(150.0, 3e-7))
    check("eta0 gdot/E_Y = 3e-7 at r_p 150 <-> S_eff = 3.23e-4 (MODEL.md 1.3)",
          abs(s - math.pi / (64 * 150.0 ** 4 * 3e-7)) < 1e-18 and abs(s - 3.23e-4) < 1e-6, f"{s:.4e}")
    check("eta0_gdot_over_EY inverts seff_from_eta0_gdot_over_EY",
          abs(float(analysis.eta0_gdot_over_EY(75.0, 0.05)) /
              float(analysis.seff_from_eta0_gdot_over_EY(75.0, 0.05)) - 1) < 1e-14)
    check("sigma L^4/(E_Y I) = eta_sp / S_eff", float(analysis.stress_L4_over_EI(0.2, 0.01)) == 20.0)
    # N1 of the Batchelor stress of random rods, sigma_ij = c <p_i p_j p_x p_z>,
    # against the closed form used for rigid rods (analysis.n1_slender_body)
    rng = np.random.default_rng(19)
    p = rng.normal(size=(5000, 3))
    p /= np.linalg.norm(p, axis=1)[:, None]
    c = analysis.slender_body_prefactor(20.0, 75.0)
    pp = p[:, :, None] * p[:, None, :] * (p[:, 0] * p[:, 2])[:, None, None]
    sig = c * pp.mean(axis=0)
    six = np.array([sig[0, 0], sig[1, 1], sig[2, 2], sig[0, 1], sig[0, 2], sig[1, 2]])
    n1 = float(analysis.n1(six))
    check("N1 = sigma_xx - sigma_zz of the rod stress equals n1_slender_body",
          abs(n1 - analysis.n1_slender_body(20.0, 75.0, p)) < 1e-14, f"{n1:.3e}")
    check("N1/E_Y = (N1/eta0 gdot)(eta0 gdot/E_Y)",
          abs(float(analysis.n1_over_EY(2.0, 150.0, 3.23e-4)) / (2.0 * 3.0e-7) - 1) < 2e-3)


@test
def test_chain_and_cox_periods():
    # MODEL.md 3.4 table: (75, 5): 282.8 model vs 281.4 Cox (+0.52 %); (150, 5): 580.8 vs 522.2
    _, _, t75 = analysis.chain_period(75.0, 5)
    _, _, t150 = analysis.chain_period(150.0, 5)
    check("chain and Cox periods of MODEL.md 3.4 (282.8/281.4, 580.8/522.2)",
          abs(t75 - 282.8) < 0.05 and abs(analysis.cox_period(75.0) - 281.4) < 0.05
          and abs(t150 - 580.8) < 0.05 and abs(analysis.cox_period(150.0) - 522.2) < 0.05,
          f"{t75:.2f} {analysis.cox_period(75.0):.2f} {t150:.2f} {analysis.cox_period(150.0):.2f}")


@test
def test_replicate_confidence_interval():
    check("t quantiles: t(1) = 12.706, t(4) = 2.776, t(>30) = 1.96",
          analysis.t_975(1) == 12.7062 and analysis.t_975(4) == 2.7764 and analysis.t_975(100) == 1.96)
    rng = np.random.default_rng(23)
    cover = 0
    trials = 6000
    for _ in range(trials):
        m, h, n = analysis.replicate_mean(rng.normal(loc=1.0, size=3))
        cover += abs(m - 1.0) <= h
    # binomial standard error of the coverage: sqrt(0.95 0.05 / 6000) = 0.0028
    check("95 % interval of 3 replicates covers the true mean 95 % of the time (+- 0.012)",
          abs(cover / trials - 0.95) < 0.012, f"{cover / trials:.4f}")
    m, h, n = analysis.replicate_mean([0.5])
    check("one replicate: no interval (nan)", n == 1 and math.isnan(h))


if __name__ == "__main__":
    raise SystemExit(main())
