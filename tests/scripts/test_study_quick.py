#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""One study in --quick mode as the test suite runs it (ctest label
'studies'): python3 -m lammps_fiber.study FIG --quick must pass its own
checks (the trends a short run can show) and write FIG.csv with the columns
the issue asks for, a '#' header with the version and the strain, and FIG.png.

    test_study_quick.py FIG OUTDIR
"""
import os
import subprocess
import sys

REQUIRED = {   # issue 10: the CSV columns every study must have
    "fig4": ["nl3", "theta_eq", "n_seg", "mu_s", "eta_sp", "eta_sp_err", "strain"],
    "fig5": ["theta_eq", "eta_sp", "eta_sp_err", "n_c", "strain"],
    "fig6": ["theta_eq", "phi_eq", "mu_s", "eta_sp", "eta_sp_err", "n_c", "strain"],
    "fig7": ["r_p", "eta0_gdot_over_EY", "eta_sp", "n1_over_EY", "strain"],
    "fig8": ["system", "nl3", "eta_sp", "eta_sp_err", "strain"],
    "fig9": ["phi_volume", "intercept", "slope", "beta", "beta_err"],
    "fig10": ["mu_s", "g_001L", "strain"],
    "fig11": ["system", "inv_seff", "eta_sp", "g_001L", "strain"],
    "fig12": ["r_p", "n_seg", "T_model", "dev_cox_percent"],
}
SECOND = {"fig9": "fig9_stress.csv", "fig10": "fig10_gr.csv"}
# pictures of the fibers (lammps_fiber.render of the points' last snapshots)
PICTURES = {"fig10": ["fig10_fibers_mu1.png", "fig10_fibers_mu20.png"]}


def main():
    fig, out = sys.argv[1], sys.argv[2]
    repo = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.path.join(repo, "python") + (os.pathsep + env["PYTHONPATH"]
                                                       if env.get("PYTHONPATH") else "")
    env.setdefault("MPLBACKEND", "Agg")
    r = subprocess.run([sys.executable, "-m", "lammps_fiber.study", fig, "--quick", "--out", out,
                        "--overwrite"], env=env, timeout=1200)
    bad = []
    if r.returncode != 0:
        bad.append(f"the study exited with status {r.returncode}")
    csv = os.path.join(out, f"{fig}.csv")
    if not os.path.exists(csv):
        bad.append(f"{csv} missing")
    else:
        with open(csv) as fh:
            lines = fh.read().splitlines()
        head = [l for l in lines if l.startswith("#")]
        body = [l for l in lines if not l.startswith("#")]
        cols = body[0].split(",") if body else []
        miss = [c for c in REQUIRED[fig] if c not in cols]
        if miss:
            bad.append(f"{csv} lacks the columns {miss}")
        if len(body) < 2:
            bad.append(f"{csv} has no rows")
        if not (head and head[0].startswith("# FIBER ") and any("strain" in h for h in head)):
            bad.append(f"{csv}: the header does not give the version and the strain")
    if not os.path.exists(os.path.join(out, f"{fig}.png")):
        bad.append(f"{fig}.png missing")
    if fig in SECOND and not os.path.exists(os.path.join(out, SECOND[fig])):
        bad.append(f"{SECOND[fig]} missing")
    for png in PICTURES.get(fig, []):
        if not os.path.exists(os.path.join(out, png)) or os.path.getsize(os.path.join(out, png)) < 10000:
            bad.append(f"{png} missing or empty")
    for b in bad:
        print(f"FAIL: {b}")
    print("PASS" if not bad else "FAIL")
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
