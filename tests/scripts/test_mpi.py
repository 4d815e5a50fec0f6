# SPDX-License-Identifier: GPL-2.0-only
"""The same sheared rod suspension on 1, 2 and 4 MPI ranks: trajectories agree
to 1e-10 (relative to the box) and the stress to 1e-10 relative. Rods cross
processor and periodic boundaries (fix deform xz, remap v, flips)."""
import os
import tempfile

from fibertest import Results, run_lmp, write_rods

SCRIPT = """
units lj
atom_style fiberseg
read_data rods.data
comm_modify cutoff 2.5
timestep 0.01
fix flow all deform 1 xz erate 1.0 remap v flip yes
fix push all addforce 0.0 0.0 0.02
fix move all fiber/inertialess eta0 1.0 scheme ab2
compute sig all stress/slenderbody
compute p all property/atom px py pz
fix out all ave/time 100 1 100 c_sig[1] c_sig[5] c_sig[7] c_sig[8] file stress.txt format " %.17g"
dump d all custom 3000 traj.dump id x y z c_p[1] c_p[2] c_p[3] omegax omegay omegaz
dump_modify d sort id format float %.17g
run 3000
"""


def read_dump(path):
    rows = {}
    with open(path) as f:
        lines = f.read().split("ITEM: TIMESTEP")[-1].splitlines()
    start = [i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")][0]
    for l in lines[start + 1:]:
        v = l.split()
        rows[int(v[0])] = [float(c) for c in v[1:]]
    return rows


def read_stress(path):
    with open(path) as f:
        return [[float(c) for c in l.split()] for l in f if l.strip() and not l.startswith("#")]


def main():
    res = Results()
    base = tempfile.mkdtemp(prefix="fiber_mpi_")
    out = {}
    for np in (1, 2, 4):
        d = os.path.join(base, "np%d" % np)
        os.makedirs(d)
        write_rods(os.path.join(d, "rods.data"), 60, 12.0, 0.05, 1.0, seed=7)
        rc, log = run_lmp(SCRIPT, d, nprocs=np, timeout=600)
        res.check(rc == 0, "run on %d ranks" % np, log[-2000:] if rc != 0 else "")
        if rc == 0:
            out[np] = (read_dump(os.path.join(d, "traj.dump")), read_stress(os.path.join(d, "stress.txt")))
    if 1 in out:
        ref_traj, ref_sig = out[1]
        for np in (2, 4):
            if np not in out:
                continue
            traj, sig = out[np]
            dmax = max(abs(a - b) for k in ref_traj for a, b in zip(ref_traj[k], traj[k]))
            res.check(set(traj) == set(ref_traj) and dmax < 1e-10 * 12.0,
                      "trajectories 1 vs %d ranks" % np, "max diff %g" % dmax)
            smax = max(abs(a - b) / max(abs(a), 1e-300) for ra, rb in zip(ref_sig, sig) for a, b in zip(ra, rb))
            res.check(len(sig) == len(ref_sig) and smax < 1e-10, "stress 1 vs %d ranks" % np,
                      "max rel diff %g" % smax)
            print("  np=%d: max trajectory diff %.3g, max stress rel diff %.3g" % (np, dmax, smax))
    res.finish()


if __name__ == "__main__":
    main()
