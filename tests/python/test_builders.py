#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Tests of the jointed-fiber builders of lammps_fiber.build (MODEL.md 1.1,
1.5, 4.2, 4.4, 4.5, 7.7). A plain script:

    FIBER_BUILD_DIR=<build dir> PYTHONPATH=<repo>/python /usr/bin/python3 tests/python/test_builders.py

Prints one line per check and 'N passed, M failed' at the end; exit code 0 if
all passed, 1 otherwise. LAMMPS runs as a subprocess ($FIBER_BUILD_DIR/lmp_fiber)
with a timeout. The overlap and distance checks here are independent of the
builder's own routines (candidate enumeration instead of Ericson's clamping,
explicit image shifts instead of the minimum image, no cell list).
"""

import itertools
import math
import os
import sys
import time
from fractions import Fraction

from harness import BUILD, PY, TMP, check, main, test
from harness import run_sub as _run_sub

import numpy as np

from lammps_fiber import build

LMP = os.path.join(BUILD, "lmp_fiber")

# MODEL.md 4.5: (theta_eq, phi_eq) -> (end-to-end / L, R_g(centres) / L), N_seg = 5
SHAPE_TABLE = {
    (0.0, 0.0): (1.000, 0.2828),
    (0.1, 0.0): (0.990, 0.2815),
    (0.3, 0.0): (0.912, 0.2710),
    (0.5, 0.0): (0.767, 0.2512),
    (0.8, 0.0): (0.467, 0.2091),
    (0.8, 0.7): (0.648, 0.2214),
}


def run_sub(args, timeout=120):
    return _run_sub(args, timeout=timeout)


def raises(fn, *args, **kwargs):
    """The BuildError message, or None if fn did not raise one."""
    try:
        fn(*args, **kwargs)
    except build.BuildError as exc:
        return str(exc)
    return None


# ---------------------------------------------------------------------------
# independent reference routines
# ---------------------------------------------------------------------------

def rot_axis(axis, angle):
    """Rotation matrix about a coordinate axis (0, 1, 2), right-handed."""
    c, s = math.cos(angle), math.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R = np.eye(3)
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


def ref_segment_distance(c1, p1, l1, c2, p2, l2):
    """Closest distance of segments by enumerating the candidates of a convex
    quadratic on a rectangle: the interior stationary point (if admissible) and
    the minimiser on each of the four edges. Vectorised over leading axes."""
    c1, p1, c2, p2 = (np.asarray(v, dtype=float) for v in (c1, p1, c2, p2))
    r = c1 - c2
    b = np.sum(p1 * p2, -1)
    c = np.sum(p1 * r, -1)
    f = np.sum(p2 * r, -1)

    def dist(s, t):
        v = r + s[..., None] * p1 - t[..., None] * p2
        return np.sqrt(np.sum(v * v, -1))

    cands = []
    for sv in (-l1, l1):
        s = np.full_like(b, sv)
        cands.append(dist(s, np.clip(b * s + f, -l2, l2)))
    for tv in (-l2, l2):
        t = np.full_like(b, tv)
        cands.append(dist(np.clip(b * t - c, -l1, l1), t))
    den = 1.0 - b * b
    ok = den > 1e-9
    s = np.where(ok, (b * f - c) / np.where(ok, den, 1.0), 0.0)
    t = np.where(ok, (f - b * c) / np.where(ok, den, 1.0), 0.0)
    inside = ok & (np.abs(s) <= l1) & (np.abs(t) <= l2)
    cands.append(np.where(inside, dist(s, t), np.inf))
    return np.min(np.array(cands), axis=0)


def exact_segment_d2(c1, p1, l1, c2, p2, l2):
    """Squared closest distance of two segments in exact rational arithmetic
    (the float inputs are exact rationals): for the convex quadratic on the
    rectangle, the minimum over the interior stationary point (if admissible)
    and the clamped minimiser on each of the four edges; exact ties and the
    parallel case need no threshold."""
    F = Fraction
    c1, p1, c2, p2 = ([F(float(v)) for v in a] for a in (c1, p1, c2, p2))
    l1, l2 = F(float(l1)), F(float(l2))
    r = [u - v for u, v in zip(c1, c2)]
    dot = lambda u, v: sum(a * b for a, b in zip(u, v))    # noqa: E731
    A, E, B = dot(p1, p1), dot(p2, p2), dot(p1, p2)         # |p|^2 need not be exactly 1
    C, G = dot(p1, r), dot(p2, r)

    def d2(s, t):
        v = [ri + s * a - t * bb for ri, a, bb in zip(r, p1, p2)]
        return dot(v, v)

    def clamp(v, h):
        return max(-h, min(h, v))

    cands = [d2(sv, clamp((B * sv + G) / E, l2)) for sv in (-l1, l1)]
    cands += [d2(clamp((B * tv - C) / A, l1), tv) for tv in (-l2, l2)]
    den = A * E - B * B
    if den != 0:
        s = (B * G - C * E) / den
        t = (A * G - B * C) / den
        if abs(s) <= l1 and abs(t) <= l2:
            cands.append(d2(s, t))
    return float(min(cands))


def brute_force_min_gap(data):
    """Smallest surface gap over all pairs of segments that are not joined, from
    a read_data() dict: segments of different fibers, a fiber against its own
    periodic images, and non-adjacent segments of one fiber. Every pair, explicit
    shifts k in {-1, 0, 1}^3 of the wrapped centres (enough for cell sides above
    the reach; no minimum image); the pair of segment i with itself or with its
    chain neighbour is skipped only at the shift given by the image flags,
    k = image_i - image_j (that is the fiber itself, unwrapped)."""
    x, p, l, b, fid = data["x"], data["axis"], data["halflen"], data["radius"], data["fiber"]
    img, ids = data["image"], data["id"]
    Lb = data["box"].lengths
    n = len(x)
    ks = np.array(list(itertools.product((-1, 0, 1), repeat=3)), int)
    shifts = ks * Lb
    reach = 2 * (l.max() + b.max()) + 0.1
    best, pairs = math.inf, 0
    for i in range(n):
        dr = x[i][None, None, :] - x[None, :, :] + shifts[:, None, :]     # (27, n, 3)
        joined = (fid == fid[i]) & (np.abs(ids - ids[i]) <= 1)            # itself, neighbours
        true_shift = np.all(ks[:, None, :] == (img[i] - img)[None, :, :], axis=-1)   # (27, n)
        use = ~(true_shift & joined[None, :])
        use &= np.sum(dr * dr, -1) < reach * reach
        k, j = np.nonzero(use)
        if k.size == 0:
            continue
        pairs += k.size
        d = ref_segment_distance(dr[k, j], p[i], l[i], 0.0, p[j], l[j])
        best = min(best, float(np.min(d - b[i] - b[j])))
    return best, pairs


def joint_closure_error(data):
    """Max |x_i + l p_i - (x_j - l p_j)| over the bonds, in unwrapped coordinates."""
    xu, p, l = data["x_unwrapped"], data["axis"], data["halflen"]
    pos = {a: k for k, a in enumerate(data["id"])}
    err = 0.0
    for _, i, j in data["bonds"]:
        a, c = pos[i], pos[j]
        err = max(err, float(np.linalg.norm(xu[a] + l[a] * p[a] - (xu[c] - l[c] * p[c]))))
    return err


# ---------------------------------------------------------------------------
# quaternions and the equilibrium rotation
# ---------------------------------------------------------------------------

@test
def test_quat_eq_convention():
    rng = np.random.default_rng(1)
    err_prod = err_mat = err_chain = err_st = 0.0
    for _ in range(50):
        th, ph = rng.uniform(0, math.pi), rng.uniform(-math.pi, math.pi)
        qe = build.quat_eq(th, ph)
        q1 = np.array([math.cos(th / 2), math.sin(th / 2), 0, 0])    # R_e1(theta)
        q3 = np.array([math.cos(ph / 2), 0, 0, math.sin(ph / 2)])    # R_e3(phi)
        err_prod = max(err_prod, np.max(np.abs(build.quat_multiply(q1, q3) - qe)))
        err_mat = max(err_mat, np.max(np.abs(build.quat_to_matrix(qe)
                                             - rot_axis(0, th) @ rot_axis(2, ph))))
        a, c = build.random_quaternion(rng), build.random_quaternion(rng)
        err_chain = max(err_chain, np.max(np.abs(build.quat_to_matrix(build.quat_multiply(a, c))
                                                 - build.quat_to_matrix(a) @ build.quat_to_matrix(c))))
        # swing-twist of Q_j = q_{j-1}* (x) q_j returns (theta_eq, phi_eq) (MODEL.md 4.2)
        quats, _, axes = build.fiber_shape(3, 1.0, th, ph, build.random_quaternion(rng))
        conj = quats[0] * np.array([1, -1, -1, -1])
        Q = build.quat_multiply(conj, quats[1])
        phi_back = 2 * math.atan2(Q[3], Q[0])
        theta_back = math.acos(np.clip(np.dot(axes[0], axes[1]), -1, 1))
        err_st = max(err_st, abs(theta_back - th),
                     abs((phi_back - ph + math.pi) % (2 * math.pi) - math.pi))
    check("quat_eq(theta, phi) = q_e1(theta) (x) q_e3(phi)", err_prod < 1e-15, f"{err_prod:.1e}")
    check("R(quat_eq) = R_e1(theta) R_e3(phi) as matrices", err_mat < 1e-15, f"{err_mat:.1e}")
    check("R(a (x) b) = R(a) R(b) (composition convention)", err_chain < 1e-14, f"{err_chain:.1e}")
    check("swing-twist of q_{j-1}* (x) q_j gives back (theta_eq, phi_eq)", err_st < 1e-12,
          f"{err_st:.1e}")
    # R_j = R_{j-1} Q_eq as matrices, p_j = R_j e3, unit quaternions
    qf = build.random_quaternion(rng)
    quats, r, axes = build.fiber_shape(6, 1.3, 0.4, 0.9, qf)
    Qm = rot_axis(0, 0.4) @ rot_axis(2, 0.9)
    R = build.quat_to_matrix(qf)
    e = 0.0
    for j in range(6):
        e = max(e, np.max(np.abs(build.quat_to_matrix(quats[j]) - R)), np.max(np.abs(axes[j] - R[:, 2])))
        R = R @ Qm
    check("fiber_shape: R_j = R_{j-1} Q_eq, p_j = R_j e3", e < 1e-13, f"{e:.1e}")
    check("fiber_shape: unit quaternions, first = the given one, centroid at 0",
          np.allclose(np.linalg.norm(quats, axis=1), 1, atol=1e-15, rtol=0) and
          np.allclose(quats[0], qf / np.linalg.norm(qf), atol=1e-16, rtol=0) and
          np.max(np.abs(r.mean(axis=0))) < 1e-14)
    close = np.max(np.linalg.norm(r[:-1] + 1.3 * axes[:-1] - (r[1:] - 1.3 * axes[1:]), axis=1))
    check("fiber_shape: joints close", close < 1e-14, f"{close:.1e}")


# ---------------------------------------------------------------------------
# shapes (MODEL.md 4.5)
# ---------------------------------------------------------------------------

@test
def test_shape_table():
    rng = np.random.default_rng(4)
    for (th, ph), (e2e, rg) in SHAPE_TABLE.items():
        worst = 0.0
        for _ in range(5):    # any first-segment orientation, any half-length
            hl = rng.uniform(0.5, 2.0)
            _, r, p = build.fiber_shape(5, hl, th, ph, build.random_quaternion(rng))
            s = build.shape_numbers(r, p, hl)
            worst = max(worst, abs(s["end_to_end_over_L"] - e2e) / 5e-4,
                        abs(s["rg_over_L"] - rg) / 5e-5)
        check(f"MODEL 4.5 (theta, phi) = ({th}, {ph}): end-to-end/L = {e2e}, R_g/L = {rg}",
              worst <= 1.0, f"got {s['end_to_end_over_L']:.4f}, {s['rg_over_L']:.4f}")
    # straight: one axis; U: planar; helix: not planar
    _, r, p = build.fiber_shape(5, 1.0, 0.0, 0.0, build.random_quaternion(rng))
    check("straight fiber: all axes equal", np.max(np.abs(p - p[0])) < 1e-14)
    _, r, p = build.fiber_shape(5, 1.0, 0.5, 0.0, build.random_quaternion(rng))
    ends = np.vstack([r - p, r + p])
    sv = np.linalg.svd(ends - ends.mean(axis=0), compute_uv=False)
    check("U shape (phi = 0): segment ends in one plane", sv[2] < 1e-13, f"{sv[2]:.1e}")
    _, r, p = build.fiber_shape(5, 1.0, 0.8, 0.7, build.random_quaternion(rng))
    ends = np.vstack([r - p, r + p])
    sv = np.linalg.svd(ends - ends.mean(axis=0), compute_uv=False)
    check("helix (phi = 0.7): segment ends not in one plane", sv[2] > 0.1, f"{sv[2]:.3f}")


@test
def test_single_fiber_file():
    # a fiber across the periodic boundary: image flags make the chain contiguous
    for (th, ph), (e2e, rg) in SHAPE_TABLE.items():
        path = os.path.join(TMP, f"data.one_{th}_{ph}")
        build.write_single_fiber(path, 5, 75, (1.0, 0.3, 0.2), 14.0, theta_eq=th, phi_eq=ph,
                                 centroid=(6.5, -6.8, 0.3))
        d = build.read_data(path)
        s = build.shape_numbers(d["x_unwrapped"], d["axis"], 1.0)
        lo, hi = np.array(d["box"].lo), np.array(d["box"].hi)
        check(f"single_fiber file ({th}, {ph}): shape numbers from the unwrapped file, "
              f"image flags used, joints close",
              abs(s["end_to_end_over_L"] - e2e) < 5e-4 and abs(s["rg_over_L"] - rg) < 5e-5 and
              np.any(d["image"] != 0) and np.all(d["x"] >= lo) and np.all(d["x"] < hi) and
              joint_closure_error(d) < 1e-12 and
              np.allclose(d["x_unwrapped"].mean(axis=0), [6.5, -6.8, 0.3], atol=1e-13, rtol=0),
              f"{s['end_to_end_over_L']:.4f} {s['rg_over_L']:.4f}, images "
              f"{sorted(set(map(tuple, d['image'].tolist())))}")
    d = build.read_data(os.path.join(TMP, "data.one_0.3_0.0"))
    check("single_fiber: 5 atoms, bonds 1-2 2-3 3-4 4-5 of type 1, radius l N / r_p",
          len(d["id"]) == 5 and d["bonds"].tolist() == [[1, 1, 2], [1, 2, 3], [1, 3, 4], [1, 4, 5]]
          and np.allclose(d["radius"], 5 / 75, rtol=1e-15))
    segs, _, _ = build.single_fiber(4, 20, (0.5, 0.5, 0.5, 0.5), 30.0)
    check("single_fiber with a quaternion: first segment has it",
          np.allclose(segs[0].quat, [0.5] * 4, atol=1e-16))
    text = open(os.path.join(TMP, "data.one_0.3_0.0")).read()
    check("file: '4 bonds', '1 bond types', triclinic, no Velocities / Bond Coeffs",
          "\n4 bonds\n" in text and "\n1 bond types\n" in text and "0 0 0 xy xz yz" in text
          and "Velocities" not in text and "Coeffs" not in text)


# ---------------------------------------------------------------------------
# segment-segment distance
# ---------------------------------------------------------------------------

@test
def test_segment_distance():
    rng = np.random.default_rng(9)
    n = 20000
    c1, c2 = rng.normal(size=(n, 3)) * 1.5, rng.normal(size=(n, 3)) * 1.5
    p1 = rng.normal(size=(n, 3))
    p1 /= np.linalg.norm(p1, axis=1)[:, None]
    p2 = rng.normal(size=(n, 3))
    p2 /= np.linalg.norm(p2, axis=1)[:, None]
    l1, l2 = rng.uniform(0.2, 2, n), rng.uniform(0.2, 2, n)
    # a quarter nearly parallel or exactly (anti-)parallel
    k = n // 4
    p2[:k] = p1[:k] * np.where(rng.random(k) < 0.5, 1, -1)[:, None]
    p2[k:2 * k] = p1[k:2 * k] + 1e-9 * rng.normal(size=(k, 3))
    p2[k:2 * k] /= np.linalg.norm(p2[k:2 * k], axis=1)[:, None]
    d, s, t = build.segment_closest(c1, p1, l1, c2, p2, l2)
    ref = ref_segment_distance(c1, p1, l1, c2, p2, l2)
    err = np.max(np.abs(d - ref))
    check("segment_closest = candidate enumeration (20000 pairs incl. parallel)", err < 1e-12,
          f"{err:.1e}")
    # exact rational arithmetic (Fractions) on 300 pairs of each kind: Ericson's
    # clamping sequence with the exact interior point, squared distance exact
    worst = 0.0
    for kidx in list(range(0, 300)) + list(range(k, k + 300)) + list(range(2 * k, 2 * k + 300)):
        d2 = exact_segment_d2(c1[kidx], p1[kidx], l1[kidx], c2[kidx], p2[kidx], l2[kidx])
        worst = max(worst, abs(d[kidx] - math.sqrt(d2)))
    check("segment_closest = exact rational result (parallel, nearly parallel, general)",
          worst < 1e-13, f"{worst:.1e}")
    pts = np.linalg.norm(c1 + s[:, None] * p1 - (c2 + t[:, None] * p2), axis=1)
    check("closest points are on the segments and at distance d",
          np.all(np.abs(s) <= l1) and np.all(np.abs(t) <= l2) and np.max(np.abs(pts - d)) < 1e-13)
    # dense sampling never beats it
    m = 150
    u = np.linspace(-1, 1, 201)
    samp = np.min(np.linalg.norm((c1[:m, None, None] + (u[None, :, None] * l1[:m, None, None])[..., None] * p1[:m, None, None])
                                 - (c2[:m, None, None] + (u[None, None, :] * l2[:m, None, None])[..., None] * p2[:m, None, None]),
                                 axis=-1), axis=(1, 2))
    check("dense sampling: sampled min >= d - 1e-12 and within 0.03 of d",
          np.all(samp >= d[:m] - 1e-12) and np.max(samp - d[:m]) < 0.03,
          f"max excess {np.max(samp - d[:m]):.1e}")
    # hand cases
    e = np.array([1.0, 0, 0])
    cases = [
        ("collinear, gap 1", (0, 0, 0), e, 1, (3, 0, 0), e, 1, 1.0),
        ("collinear overlapping", (0, 0, 0), e, 1, (1, 0, 0), -e, 1, 0.0),
        ("parallel offset 0.5, overlapping in x", (0, 0, 0), e, 1, (1.5, 0.5, 0), e, 1, 0.5),
        ("parallel, end to end", (0, 0, 0), e, 1, (4, 3, 0), e, 1, math.hypot(2, 3)),
        ("crossing at 90 deg, 0.3 apart", (0, 0, 0), e, 1, (0, 0, 0.3), (0, 1, 0), 1, 0.3),
        ("T shape", (0, 0, 0), e, 1, (0, 2, 0), (0, 1, 0), 0.5, 1.5),
    ]
    for name, a, pa, la, b_, pb, lb, want in cases:
        got = float(build.segment_distance(np.array(a, float), np.array(pa, float), la,
                                           np.array(b_, float), np.array(pb, float), lb))
        check(f"segment distance, {name} = {want:.4g}", abs(got - want) < 1e-15, f"{got!r}")


# ---------------------------------------------------------------------------
# suspensions
# ---------------------------------------------------------------------------

SUSP = dict(nseg=5, rp=75, zeta=2, seed=1, nl3=20, theta_eq=0.1, phi_eq=0.0)


@test
def test_suspension():
    path = os.path.join(TMP, "data.fibers")
    info = {}
    t0 = time.perf_counter()
    build.write_fibers(path, info=info, **SUSP)
    dt = time.perf_counter() - t0
    check("160 fibers x 5 segments at nL^3 = 20, r_p = 75, zeta = 2 in < 5 s",
          info["n_fibers"] == 160 and dt < 5.0,
          f"{dt:.2f} s, {info['trials']} trials, {info['rejected']} rejected")
    d = build.read_data(path)
    n = len(d["id"])
    check("800 atoms, 640 bonds, fibers 1..160 with consecutive atom IDs",
          n == 800 and len(d["bonds"]) == 640 and
          np.array_equal(d["fiber"], np.repeat(np.arange(1, 161), 5)))
    check("bonds: type 1, segment k -> k+1 of the same fiber",
          np.all(d["bonds"][:, 0] == 1) and np.all(d["bonds"][:, 2] == d["bonds"][:, 1] + 1) and
          np.all(d["fiber"][d["bonds"][:, 1] - 1] == d["fiber"][d["bonds"][:, 2] - 1]))
    err = joint_closure_error(d)
    check("joint closure |x_i + l p_i - (x_j - l p_j)| < 1e-12 (unwrapped)", err < 1e-12, f"{err:.1e}")
    lo, hi = np.array(d["box"].lo), np.array(d["box"].hi)
    crossing = sum(len(set(map(tuple, d["image"][d["fiber"] == f].tolist()))) > 1
                   for f in range(1, 161))
    check("centres in [lo, hi); some fibers cross the boundary (mixed image flags)",
          np.all(d["x"] >= lo) and np.all(d["x"] < hi) and crossing > 0,
          f"{crossing} fibers cross")
    check("cubic cell of side zeta L = 20, radius l N / r_p",
          np.allclose(d["box"].lengths, 20) and np.allclose(d["radius"], 5 / 75, rtol=1e-15)
          and np.allclose(d["halflen"], 1))
    t0 = time.perf_counter()
    gap, pairs = brute_force_min_gap(d)
    check("no overlaps: brute-force min surface gap over all pairs and images > 0", gap > 0,
          f"min h = {gap:.4g} ({pairs} close pairs, {time.perf_counter() - t0:.1f} s)")
    segs = [build.Segment(fiber=f, radius=b, halflen=l, quat=q, x=x, image=i)
            for f, b, l, q, x, i in zip(d["fiber"], d["radius"], d["halflen"], d["quat"], d["x"],
                                        d["image"])]
    mg = build.min_surface_gap(segs, d["box"])
    check("min_surface_gap() agrees with the brute force", abs(mg - gap) < 1e-12, f"{mg:.6g}")
    # each fiber has the shape of MODEL 4.5 (theta 0.1)
    worst = 0.0
    for f in range(1, 161):
        m = d["fiber"] == f
        s = build.shape_numbers(d["x_unwrapped"][m], d["axis"][m], 1.0)
        worst = max(worst, abs(s["end_to_end_over_L"] - 0.990), abs(s["rg_over_L"] - 0.2815) * 10)
    check("every fiber in the file has the (0.1, 0) shape", worst < 5e-4, f"{worst:.1e}")
    # isotropy and uniformity over a larger cell
    segs, box, _ = build.fibers(5, 75, 4, 3, nl3=20)
    p1 = np.array([s.axis for s in segs[::5]])
    cen = np.array([np.mean([s.unwrapped(box) for s in segs[k:k + 5]], axis=0)
                    for k in range(0, len(segs), 5)])
    m2 = p1.T @ p1 / len(p1)
    frac = (cen - np.array(box.lo)) / box.lengths % 1.0
    check("1280 fibers: first-segment axes isotropic, centroids uniform",
          len(p1) == 1280 and np.max(np.abs(m2 - np.eye(3) / 3)) < 0.04 and
          np.max(np.abs(frac.mean(axis=0) - 0.5)) < 0.03,
          f"max|<pp> - I/3| = {np.max(np.abs(m2 - np.eye(3) / 3)):.3f}")


@test
def test_suspension_variants():
    # volume fraction: Phi = 0.003 at r_p = 75 is nL^3 = 21.5 (MODEL.md 1.1)
    info = {}
    segs, box, bonds = build.fibers(5, 75, 2, 1, phi_volume=0.003, info=info)
    check("phi_volume 0.003, r_p 75: nL^3 = 4 Phi r_p^2 / pi = 21.49, N_fib = round(21.49 * 8) = 172",
          abs(build.nl3_from_volume_fraction(0.003, 75) - 21.4859) < 1e-4 and
          info["n_fibers"] == 172 and len(segs) == 860 and len(bonds) == 688, str(info["n_fibers"]))
    # helix, U, and dense/small-cell cases with the images that the minimum image misses
    for name, kw in (("helix (0.8, 0.7)", dict(nseg=5, rp=75, zeta=2, nl3=20, theta_eq=0.8, phi_eq=0.7)),
                     ("U (0.5, 0), nL^3 = 60", dict(nseg=5, rp=75, zeta=1.5, nl3=60, theta_eq=0.5)),
                     ("rods N_seg = 1, cell 3 (< 2 reach)", dict(nseg=1, rp=10, zeta=1.5, nl3=5)),
                     ("zeta = 1: fibers as long as the cell", dict(nseg=5, rp=10, zeta=1.0, nl3=4)),
                     ("min_gap 0.05", dict(nseg=3, rp=20, zeta=2, nl3=30, min_gap=0.05))):
        path = os.path.join(TMP, "data.var")
        info = {}
        build.write_fibers(path, seed=5, info=info, **kw)
        d = build.read_data(path)
        gap, _ = brute_force_min_gap(d)
        check(f"{name}: {info['n_fibers']} fibers, joints close, brute-force gap > min_gap",
              gap > kw.get("min_gap", 0.0) and joint_closure_error(d) < 1e-12,
              f"min h = {gap:.4g}, {info['rejected']} rejected")
    segs, _, bonds = build.fibers(1, 10, 3, 1, nl3=2)
    check("N_seg = 1: no bonds", len(bonds) == 0 and len(segs) == 54)


@test
def test_reproducible():
    a, b, c = (os.path.join(TMP, f"data.rep{k}") for k in "abc")
    build.write_fibers(a, **SUSP)
    build.write_fibers(b, **SUSP)
    build.write_fibers(c, **dict(SUSP, seed=2))
    check("same seed gives the same file", open(a).read() == open(b).read())
    check("another seed gives another file", open(a).read() != open(c).read())


@test
def test_refusals():
    base = dict(nseg=5, rp=75, zeta=2, seed=1, nl3=20)
    cases = [
        ("nseg = 0", dict(nseg=0), "nseg"),
        ("nseg = 2.5", dict(nseg=2.5), "nseg"),
        ("rp = 0", dict(rp=0), "rp"),
        ("rp = -3", dict(rp=-3.0), "rp"),
        ("theta = pi", dict(theta_eq=math.pi), "theta_eq"),
        ("theta = -0.1", dict(theta_eq=-0.1), "theta_eq"),
        ("phi = 4", dict(phi_eq=4.0), "phi_eq"),
        ("nl3 = -1", dict(nl3=-1.0), "nl3"),
        ("nl3 = 0", dict(nl3=0.0), "nl3"),
        ("nl3 = 0.01 (no fiber)", dict(nl3=0.01), "no fiber"),
        ("nl3 and phi_volume", dict(phi_volume=0.003), "exactly one"),
        ("neither", dict(nl3=None), "exactly one"),
        ("phi_volume = 1.5", dict(nl3=None, phi_volume=1.5), "phi_volume"),
        ("zeta = 0.1", dict(zeta=0.1), "zeta"),
        ("seed = -1", dict(seed=-1), "seed"),
        ("max_tries = 0", dict(max_tries=0), "max_tries"),
        ("min_gap = -1", dict(min_gap=-1.0), "min_gap"),
        ("self-overlapping shape (theta 2.5)", dict(theta_eq=2.5), "overlaps itself"),
        ("too dense (rp 10, nL^3 100)", dict(rp=10, nl3=100, max_tries=20), "no overlap-free placement"),
        ("Phi >= 1 (rp 10, nL^3 200)", dict(rp=10, nl3=200), "cannot fit"),
    ]
    for name, kw, word in cases:
        args = dict(base)
        args.update(kw)
        msg = raises(build.fibers, **args)
        check(f"fibers({name}) raises BuildError naming '{word}'",
              msg is not None and word in msg and isinstance(build.BuildError(""), ValueError),
              (msg or "no error")[:110])
    for name, kw, word in (("box smaller than the fiber's reach", dict(box=8.0, orientation=(1, 0, 0)), "own periodic image"),
                           ("zero axis", dict(orientation=(0, 0, 0)), "axis"),
                           ("box too small for a segment", dict(box=2.0), "box"),
                           ("theta = 3.5", dict(theta_eq=3.5), "theta_eq")):
        args = dict(nseg=5, rp=75, orientation=(0, 0, 1), box=30.0)
        args.update(kw)
        msg = raises(build.single_fiber, **args)
        check(f"single_fiber({name}) raises BuildError", msg is not None and word in msg,
              (msg or "no error")[:110])


# ---------------------------------------------------------------------------
# command line
# ---------------------------------------------------------------------------

@test
def test_cli():
    out = os.path.join(TMP, "data.cli")
    base = [PY, "-m", "lammps_fiber.build"]
    r = run_sub(base + ["fibers", "--nseg", "5", "--rp", "75", "--nl3", "20", "--zeta", "2",
                        "--theta", "0.1", "--phi", "0", "--seed", "1", "-o", out])
    check("CLI fibers (the brief's example) exits 0 and reports 160 fibers",
          r.returncode == 0 and "160 fibers" in r.stdout, (r.stdout + r.stderr).strip()[-200:])
    ref = os.path.join(TMP, "data.cli_ref")
    build.write_fibers(ref, **SUSP)
    check("CLI file = write_fibers with the same arguments",
          os.path.isfile(out) and open(out).read() == open(ref).read())
    r = run_sub(base + ["fibers", "--rp", "75", "--phi-volume", "0.003", "--zeta", "2", "--seed",
                        "3", "-o", out])
    check("CLI fibers --phi-volume 0.003 gives 172 fibers", r.returncode == 0 and
          "172 fibers" in r.stdout, (r.stdout + r.stderr).strip()[-200:])
    r = run_sub(base + ["fiber", "--nseg", "5", "--rp", "75", "--theta", "0.8", "--phi", "0.7",
                        "--axis", "1", "0", "0", "--box", "25", "-o", out])
    check("CLI fiber (one helix) exits 0, end-to-end/L = 0.648",
          r.returncode == 0 and "end-to-end/L = 0.648" in r.stdout, r.stdout.strip())
    f = ["fibers", "--rp", "75", "--zeta", "2", "--seed", "1", "-o", out]
    cases = [
        (["fibers", "--rp", "10", "--nl3", "100", "--zeta", "2", "--seed", "1", "--max-tries", "20",
          "-o", out], "no overlap-free placement"),
        (f + ["--nl3", "-1"], "nl3"),
        (f + ["--nl3", "20", "--nseg", "0"], "--nseg"),
        (f + ["--nl3", "20", "--theta", "3.2"], "theta_eq"),
        (f + ["--nl3", "20", "--theta", "2.5"], "overlaps itself"),
        (f + ["--nl3", "20", "--phi-volume", "0.003"], "not allowed with"),
        (f, "one of the arguments --nl3 --phi-volume is required"),
        (["fibers", "--rp", "0", "--nl3", "20", "--zeta", "2", "--seed", "1", "-o", out], "--rp"),
        (["fibers", "--rp", "75", "--nl3", "20", "--zeta", "0.1", "--seed", "1", "-o", out], "zeta"),
        (["fiber", "--rp", "75", "--axis", "1", "0", "0", "--box", "8", "-o", out], "periodic image"),
    ]
    for args, word in cases:
        if os.path.exists(out):
            os.remove(out)
        r = run_sub(base + args)
        lines = r.stderr.strip().splitlines()
        one_line = len(lines) == 1 or (len(lines) > 1 and lines[0].startswith("usage"))
        check(f"CLI refuses {' '.join(args[:12])}: nonzero exit, one-line error naming '{word}', "
              f"no file",
              r.returncode != 0 and one_line and "error" in lines[-1] and word in lines[-1]
              and "Traceback" not in r.stderr and not os.path.exists(out),
              lines[-1][:130] if lines else f"rc={r.returncode}")


# ---------------------------------------------------------------------------
# LAMMPS reads the files
# ---------------------------------------------------------------------------

def run_lammps(data, before_run=""):
    inp = os.path.join(TMP, "in.read")
    with open(inp, "w") as fh:
        fh.write(f"units lj\natom_style fiberseg\nbond_style zero\nread_data {data}\n"
                 f"bond_coeff *\n{before_run}run 0\n")
    return run_sub([LMP, "-in", inp, "-log", "none"], timeout=120)


@test
def test_lammps_reads():
    if not os.path.isfile(LMP):
        check(f"{LMP} exists (set FIBER_BUILD_DIR)", False)
        return
    data = os.path.join(TMP, "data.lmp")
    build.write_fibers(data, **SUSP)
    dump = os.path.join(TMP, "dump.unwrapped")
    r = run_lammps(data, "compute p all property/atom px py pz\n"
                         f"dump d all custom 1 {dump} id mol xu yu zu c_p[1] c_p[2] c_p[3] ix iy iz\n"
                         "dump_modify d sort id format float %.17g\n")
    out = r.stdout
    check("lmp_fiber reads the suspension and runs 0 steps (exit 0)",
          r.returncode == 0 and "Loop time" in out, "" if r.returncode == 0 else
          (out + r.stderr).strip()[-300:])
    check("LAMMPS reports 800 atoms and 640 bonds, 1 bond per atom at most",
          "\n  800 atoms\n" in out and "\n  640 bonds\n" in out and "1 = max bonds/atom" in out)
    check("LAMMPS special lists: 2 1-2 neighbours at most (chains)", "2 = max # of 1-2 neighbors" in out)
    if r.returncode == 0 and os.path.isfile(dump):
        rows = np.loadtxt(dump, skiprows=9)
        d = build.read_data(data)
        xu, p = rows[:, 2:5], rows[:, 5:8]
        # bonds k -> k+1 within each fiber
        m = d["bonds"][:, 1] - 1
        err = np.max(np.linalg.norm(xu[m] + p[m] - (xu[m + 1] - p[m + 1]), axis=1))
        check("in LAMMPS (xu yu zu, px py pz): joints close to 1e-12", err < 1e-12, f"{err:.1e}")
        check("LAMMPS image flags and fiber IDs are the file's",
              np.array_equal(rows[:, 8:11].astype(int), d["image"]) and
              np.array_equal(rows[:, 1].astype(int), d["fiber"]))
    # one fiber, and rods without bonds but with a bond type
    one = os.path.join(TMP, "data.lmp1")
    build.write_single_fiber(one, 5, 75, (1, 0.2, 0.1), 14.0, theta_eq=0.3, centroid=(6.5, 0, 0))
    r = run_lammps(one)
    check("lmp_fiber reads a single fiber across the boundary (5 atoms, 4 bonds)",
          r.returncode == 0 and "\n  5 atoms\n" in r.stdout and "\n  4 bonds\n" in r.stdout,
          "" if r.returncode == 0 else (r.stdout + r.stderr).strip()[-200:])
    rods = os.path.join(TMP, "data.lmp2")
    build.write_fibers(rods, 1, 10, 3, 1, nl3=2)
    r = run_lammps(rods)
    check("lmp_fiber reads an N_seg = 1 suspension (0 bonds, bond_coeff * valid)",
          r.returncode == 0 and "\n  54 atoms\n" in r.stdout,
          "" if r.returncode == 0 else (r.stdout + r.stderr).strip()[-200:])


if __name__ == "__main__":
    sys.exit(main())
