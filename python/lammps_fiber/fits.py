# SPDX-License-Identifier: GPL-2.0-only
"""Fits of the yield-stress analysis (paper Fig. 9) and related rheology
(numpy only).

* linear_fit(): weighted least squares y = a + b x with parameter errors;
* bingham_fit(): sigma_xz L^4/(E_Y I) = sigma_0* + m / S_eff, the Bingham-like
  line of Fig. 9(a); the intercept is the dimensionless (dynamic) yield stress;
* power_law_fit(): sigma_0 = A Phi^beta by a line through (ln Phi, ln sigma_0),
  Fig. 9(b) (the paper: beta = 2.75 +- 0.8);
* conversions of MODEL.md 1.3 and 5.3: eta0 gdot/E_Y = pi/(64 r_p^4 S_eff)
  (Fig. 7's abscissa), N1/E_Y, sigma_xz L^4/(E_Y I) = eta_sp/S_eff (particle
  stress; the solvent would add 1/S_eff, i.e. only to the slope);
* replicate_mean(): mean and 95 % confidence half-width of replicate runs
  (Student t), the paper's error bars.
"""

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["LinearFit", "linear_fit", "bingham_fit", "PowerLawFit", "power_law_fit",
           "eta0_gdot_over_EY", "seff_from_eta0_gdot_over_EY", "n1", "n1_over_EY",
           "stress_L4_over_EI", "t_975", "replicate_mean"]


@dataclass
class LinearFit:
    """y = intercept + slope x; errors are one standard deviation. With
    weights (y errors given) they follow from those errors (absolute); without,
    from the scatter of the residuals (s^2 (X^T X)^-1). chi2 is the weighted
    sum of squared residuals (unweighted without errors), dof = n - 2."""
    intercept: float
    slope: float
    intercept_err: float
    slope_err: float
    cov: np.ndarray
    chi2: float
    dof: int

    def __call__(self, x):
        return self.intercept + self.slope * np.asarray(x, dtype=float)


def linear_fit(x, y, y_err=None):
    """Least-squares line through (x, y), weighted by 1/y_err^2 if given."""
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    if len(x) != len(y) or len(x) < 2:
        raise ValueError("linear_fit needs x and y of equal length >= 2")
    A = np.column_stack([np.ones_like(x), x])
    if y_err is not None:
        s = np.asarray(y_err, dtype=float).ravel()
        if len(s) != len(x) or np.any(~(s > 0.0)):
            raise ValueError("y_err must be > 0 for every point")
        w = 1.0 / s
    else:
        w = np.ones_like(x)
    Aw, yw = A * w[:, None], y * w
    cov = np.linalg.inv(Aw.T @ Aw)
    p = cov @ Aw.T @ yw
    res = yw - Aw @ p
    chi2 = float(res @ res)
    dof = len(x) - 2
    if y_err is None:
        cov = cov * (chi2 / dof if dof > 0 else float("nan"))
    return LinearFit(float(p[0]), float(p[1]), float(math.sqrt(cov[0, 0])),
                     float(math.sqrt(cov[1, 1])), cov, chi2, dof)


def bingham_fit(inv_seff, stress, stress_err=None):
    """The Bingham-like line of Fig. 9(a): stress (sigma_xz L^4/(E_Y I))
    against 1/S_eff; .intercept is the dimensionless yield stress sigma_0*."""
    return linear_fit(inv_seff, stress, stress_err)


@dataclass
class PowerLawFit:
    """y = prefactor x^beta; beta_err one standard deviation;
    ln_prefactor_err the error of ln(prefactor); used: the points with y > 0
    (a logarithm needs them; the others are left out and counted in dropped)."""
    beta: float
    beta_err: float
    prefactor: float
    ln_prefactor_err: float
    dof: int
    dropped: int

    def __call__(self, x):
        return self.prefactor * np.asarray(x, dtype=float) ** self.beta


def power_law_fit(x, y, y_err=None):
    """y = A x^beta by a line through (ln x, ln y), weighted by the relative
    errors y_err/y if given. Points with y <= 0 are dropped."""
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    keep = (y > 0.0) & (x > 0.0)
    err = None
    if y_err is not None:
        err = (np.asarray(y_err, dtype=float).ravel() / np.where(keep, y, 1.0))[keep]
    if keep.sum() < 2:
        raise ValueError("a power law needs at least two points with x, y > 0")
    f = linear_fit(np.log(x[keep]), np.log(y[keep]), err)
    return PowerLawFit(f.slope, f.slope_err, math.exp(f.intercept), f.intercept_err, f.dof,
                       int((~keep).sum()))


def eta0_gdot_over_EY(rp, seff):
    """eta0 gdot / E_Y = pi / (64 r_p^4 S_eff) (I = pi b^4/4, L = 2 b r_p;
    MODEL.md 1.3)."""
    return math.pi / (64.0 * rp ** 4 * np.asarray(seff, dtype=float))


def seff_from_eta0_gdot_over_EY(rp, x):
    """S_eff of a given eta0 gdot / E_Y at aspect ratio r_p."""
    return math.pi / (64.0 * rp ** 4 * np.asarray(x, dtype=float))


def n1(stress):
    """First normal stress difference N1 = sigma_xx - sigma_zz (x flow, z
    gradient) of stress 6-vectors (xx yy zz xy xz yz), shape (..., 6)."""
    s = np.asarray(stress, dtype=float)
    return s[..., 0] - s[..., 2]


def n1_over_EY(n1_eta0_gdot, rp, seff):
    """N1/E_Y from N1 in units of eta0 gdot (as compute stress/slenderbody gives
    it with eta0 = gdot = 1): N1/E_Y = (N1/(eta0 gdot)) (eta0 gdot/E_Y)."""
    return np.asarray(n1_eta0_gdot, dtype=float) * eta0_gdot_over_EY(rp, seff)


def stress_L4_over_EI(eta_sp, seff):
    """sigma_xz L^4/(E_Y I) of the particle stress: eta_sp / S_eff (MODEL.md 5.3)."""
    return np.asarray(eta_sp, dtype=float) / np.asarray(seff, dtype=float)


# two-sided 97.5 % quantiles of Student's t for 1..30 degrees of freedom
_T975 = [12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
         2.2010, 2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
         2.0796, 2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423]


def t_975(dof):
    """97.5 % quantile of Student's t with dof degrees of freedom (>= 1; the
    normal 1.96 beyond 30, within 2 %)."""
    if dof < 1:
        raise ValueError("dof must be >= 1")
    return _T975[dof - 1] if dof <= 30 else 1.96


def replicate_mean(values):
    """(mean, 95 % half-width, n) of replicate results: t_975(n-1) s/sqrt(n);
    the half-width is nan for a single value."""
    v = np.asarray(values, dtype=float).ravel()
    n = len(v)
    if n == 0:
        raise ValueError("no values")
    if n == 1:
        return float(v[0]), float("nan"), 1
    return float(v.mean()), float(t_975(n - 1) * v.std(ddof=1) / math.sqrt(n)), n
