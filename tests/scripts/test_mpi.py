# SPDX-License-Identifier: GPL-2.0-only
"""The same sheared suspensions on 1, 2 and 4 MPI ranks: trajectories agree to
1e-10 (relative to the box) and the stress to 1e-10 relative. Rods and jointed
fibers (fix fiber/joint, explicit and implicit hinges) cross processor and
periodic boundaries (fix deform xz, remap v, flips)."""
import os
import subprocess
import sys

from fibertest import Results, read_dump, run_lmp, write_rods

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


FIBERS = """
units lj
atom_style fiberseg
bond_style zero
read_data fibers.data
bond_coeff *
timestep 0.01
fix flow all deform 1 xz erate 1.0 remap v flip yes
fix push all addforce 0.0 0.01 0.02
fix move all fiber/inertialess eta0 1.0 scheme {scheme}
fix joint all fiber/joint seff 0.05 hinges {hinges}
compute sig all stress/slenderbody
compute p all property/atom px py pz
fix out all ave/time 100 1 100 c_sig[1] c_sig[5] c_sig[7] c_sig[8] f_joint[1] f_joint[2] file stress.txt format " %.17g"
dump d all custom {steps} traj.dump id x y z c_p[1] c_p[2] c_p[3] omegax omegay omegaz
dump_modify d sort id format float %.17g
run {steps}
"""


CONTACTS = SCRIPT.replace("comm_modify cutoff 2.5\n", "special_bonds lj 0.0 1.0 1.0\npair_style fiber/friction\n"
                          "pair_coeff * * 1.0 20.0\ncompute P all pair fiber/friction\ncompute ca all fiber/contact/atom\n"
                          "compute cs all reduce sum c_ca[1]\ncompute cm all reduce max c_ca[5]\n").replace(
    "fix out all ave/time 100 1 100 c_sig[1] c_sig[5] c_sig[7] c_sig[8]",
    "fix out all ave/time 100 1 100 c_sig[1] c_sig[5] c_sig[7] c_sig[8] c_sig[13] c_P[1] c_cs c_cm").replace(
    "run 3000", "run 1500").replace("dump d all custom 3000", "dump d all custom 1500")    # compared at the end

# the same contacts with newton_pair off (each pair of an owned and a ghost
# segment computed on both sides, no reverse communication of forces): the
# same run as with newton on, to round-off, over 1000 steps. (The forces are
# summed in another order; over 1500 steps a pair at the gap cutoff, where
# the force is 2e-9 F, is in on one side of the round-off and out on the
# other, and the runs part at 1e-9.) Trajectories compared at step 1000
CONTACTS_1000 = CONTACTS.replace("run 1500", "run 1000").replace("dump d all custom 1500", "dump d all custom 1000")
CONTACTS_NEWTON_OFF = CONTACTS_1000.replace("atom_style fiberseg\n", "atom_style fiberseg\nnewton off on\n")


# jointed fibers in frictional contact: clusters of fibers on several ranks,
# solved by every rank (implicit hinges, implicit normal force, heun with its
# refined predictor). The fibers are solved by the rank of their middle
# segment with the ghost cutoff fix fiber/joint sets (half a fiber), and the
# neighbor lists are rebuilt by the flow-frame check of fix fiber/inertialess
FRICTION = FIBERS.replace("fix push all addforce 0.0 0.01 0.02\n", "").replace(
    "bond_coeff *\n", "bond_coeff *\nspecial_bonds lj 0.0 1.0 1.0\n"
    "pair_style fiber/friction normal implicit\npair_coeff * * scaled 900 20 20\n").replace(
    "fix move all fiber/inertialess eta0 1.0 scheme {scheme}", "fix move all fiber/inertialess eta0 1.0").replace(
    "f_joint[1] f_joint[2]", "f_joint[1] f_joint[2] c_sig[13] f_move[5] f_move[6] f_move[9] f_move[10] f_move[11]")


# a frictional floc: helices (theta_eq 0.8, phi_eq 0.7, mu_s 20) flocculate
# within ~10 strain units into one cluster of most of the 800 segments; from
# its restart at strain 10, on 1, 2 and 4 ranks. A cluster of more than half
# the segments has fibers of several ranks (each owns about a quarter of them
# on 4), and fibers of length L = 10 in a cell of 20 cross the periodic and
# the sheared boundary: the cluster is gathered from all ranks, solved by one
# and its forces sent back
FLOC_BUILD = """
units lj
atom_style fiberseg
bond_style zero
read_data fibers.data
bond_coeff *
special_bonds lj 0.0 1.0 1.0
pair_style fiber/friction normal implicit
pair_coeff * * scaled 900 20 20
timestep 0.004
fix flow all deform 1 xz erate 1.0 remap v flip yes
fix move all fiber/inertialess eta0 1.0
fix joint all fiber/joint seff 0.05
thermo 500
run 2500
write_restart floc.restart
"""

FLOC = """
read_restart floc.restart
special_bonds lj 0.0 1.0 1.0
pair_style fiber/friction normal implicit
pair_coeff * * scaled 900 20 20
fix flow all deform 1 xz erate 1.0 remap v flip yes
fix move all fiber/inertialess eta0 1.0
fix joint all fiber/joint seff 0.05
compute sig all stress/slenderbody
compute p all property/atom px py pz
fix out all ave/time 25 1 25 c_sig[1] c_sig[5] c_sig[7] c_sig[13] f_move[5] f_move[9] f_move[10] file stress.txt format " %.17g"
fix gap all ave/time 1 25 25 f_joint[3] mode scalar ave one file gap.txt
dump d all custom 200 traj.dump id x y z c_p[1] c_p[2] c_p[3] omegax omegay omegaz
dump_modify d sort id format float %.17g
run 200
"""

# the same floc with sub-steps at a low threshold (1 e-fold) and a low bound
# of the joint drift (2e-5 l): of the 200 steps ~75 are sub-stepped, ~10 of
# them only after heun's predictor found the contacts faster than the
# step's start, some because the whole step left a joint open by more than
# the bound (measured on the joints of every rank, with ghosts across ranks
# and the sheared boundary); such steps are taken again. The decisions and
# every sub-step's force evaluation, solve and box are global; the counts
# (f_move[15], f_move[17], f_move[18]) are in the compared output. The
# scheme is given (heun, the default here): the start that moves with its
# atoms is then set up by another path than the default's
FLOC_SUBSTEP = FLOC.replace("fix move all fiber/inertialess eta0 1.0\n",
                            "fix move all fiber/inertialess eta0 1.0 scheme heun substep 1 drift 2e-5\n").replace(
    "f_move[10] file stress.txt", "f_move[10] f_move[15] f_move[17] f_move[18] file stress.txt")


# a dense floc of the studies (bench/data: Fig. 5 theta_eq 0.6 at strain
# 1500, one cluster of ~780 of the 800 segments, ~500 sticking contacts):
# its wide factor is kept and most solves iterate on it (reuse_factor, the
# default). A cluster's factor is found by its smallest tag and stays with
# the rank that solves it, and a cluster stays with that rank while it keeps
# its name, so the same solves reuse the same factors on any number of
# ranks; the solves' counts go to their own file (f_move[19], f_move[20]).
# The settings of FLOC_BUILD, with sub-steps
DENSE_FLOC = FLOC_BUILD[:FLOC_BUILD.index("thermo")].replace("read_data fibers.data", "read_data {data}").replace(
    "fix move all fiber/inertialess eta0 1.0\n", "fix move all fiber/inertialess eta0 1.0 substep 2\n") + """compute sig all stress/slenderbody
compute p all property/atom px py pz
fix out all ave/time 25 1 25 c_sig[1] c_sig[5] c_sig[7] c_sig[13] f_move[5] f_move[9] f_move[10] file stress.txt format " %.17g"
fix solves all ave/time 1 100 100 f_move[19] f_move[20] file solves.txt
dump d all custom 100 traj.dump id x y z c_p[1] c_p[2] c_p[3] omegax omegay omegaz
dump_modify d sort id format float %.17g
run 100
"""


# the same floc moved by 0.76 along x on a fixed grid of ranks (2 x 1 x 1,
# 2 x 2 x 1), so that the fiber its cluster is named after, whose sender
# would solve it, passes from one rank to another within the 100 steps;
# the cluster stays with the rank that solved it, with its kept factor: the
# same factorisations and iterations on 1, 2 and 4 ranks
DENSE_FLOC_MOVED = DENSE_FLOC.replace("read_data {data}", "processors {px} {py} 1\nread_data {data}\n"
                                      "displace_atoms all move 0.76 0 0")


def write_fibers(path, nl3=3):
    repo = os.path.join(os.path.dirname(__file__), "..", "..")
    env = dict(os.environ, PYTHONPATH=os.path.join(repo, "python"))
    subprocess.run([sys.executable, "-m", "lammps_fiber.build", "fibers", "--nseg", "5", "--rp", "30", "--nl3", str(nl3),
                    "--zeta", "2", "--theta", "0.3", "--phi", "0.2", "--seed", "4", "-o", path],
                   check=True, env=env, capture_output=True)
# two rods sheared into each other with a stiff law at whole steps of
# dt gdot 0.2 and 0.25 (the two hard runs of the physics test
# Friction.SubstepsRecoverFromStepsThatOvershootIntoOverlap): a whole step
# and a step's last sub-step end in an overlap (too fast, or overshooting
# the deepest contact of their start) and are taken again, judged by the
# solve at the step's end, at (0.65, 0.2), (0.60, 0.3) and (0.595, 0.3) at
# list rebuilds within the step (atoms change ranks; the start moved with
# them), at (0.65, 0.2) one that flips the box (the start follows the
# flip); the rods lie on
# the boundary between the ranks' sub-domains (x = 15). The state in the
# shortest decimals, as in the physics test: the events depend on its last
# digit
OVERLAP = """
units lj
atom_style fiberseg
read_data two.data
comm_modify cutoff 11
special_bonds lj 0.0 1.0 1.0
pair_style fiber/friction normal implicit
pair_coeff * * scaled 900 200 20
timestep {dt}
fix flow all deform 1 xz erate 1.0 remap v
fix move all fiber/inertialess eta0 1.0 substep 2
fix out all ave/time {n} 1 {n} f_move[2] f_move[15] f_move[17] file stress.txt format " %.17g"
dump d all custom {n} traj.dump id x y z
dump_modify d sort id format float %.17g
run {n}
"""


def write_two_rods(path, dx):
    q = "0.7071067811865475 -0.7071067811865475 0 0"
    with open(path, "w") as f:
        f.write("FIBER test: two rods\n\n2 atoms\n1 atom types\n\n0 30 xlo xhi\n0 30 ylo yhi\n0 30 zlo zhi\n"
                "0 0 0 xy xz yz\n\nAtoms # fiberseg\n\n")
        f.write("1 1 1 0.1 1 %s %r 15 14.925\n2 2 1 0.1 1 %s 15 15 15.075\n" % (q, 15.0 + dx, q))


def read_stress(path):
    with open(path) as f:
        return [[float(c) for c in l.split()] for l in f if l.strip() and not l.startswith("#")]


def compare(res, scene, out, box, vs="1 vs {np} ranks"):
    if 1 not in out:
        return
    ref_traj, ref_sig = out[1]
    for np in (2, 4):
        if np not in out:
            continue
        traj, sig = out[np]
        dmax = max(abs(a - b) for k in ref_traj for a, b in zip(ref_traj[k], traj[k]))
        res.check(set(traj) == set(ref_traj) and dmax < 1e-10 * box,
                  "%s: trajectories %s" % (scene, vs.format(np=np)), "max diff %g" % dmax)
        smax = max(abs(a - b) / max(abs(a), 1e-300) for ra, rb in zip(ref_sig, sig) for a, b in zip(ra, rb))
        res.check(len(sig) == len(ref_sig) and smax < 1e-10, "%s: stress %s" % (scene, vs.format(np=np)),
                  "max rel diff %g" % smax)
        print("  %s, %s: max trajectory diff %.3g, max stress rel diff %.3g" % (scene, vs.format(np=np), dmax, smax))


def check_joint_gaps(res, base, scene, np):
    """The largest joint gap before projection of a floc scene's 200 steps
    (gap.txt, every 25): the hard-case bound 1e-3 l (l = 1)."""
    gaps = read_stress(os.path.join(base, "%s_np%d" % (scene, np), "gap.txt"))
    res.check(len(gaps) == 8 and max(r[1] for r in gaps) < 1e-3,
              "%s on %d ranks: joint gaps < 1e-3 l (l = 1)" % (scene, np), str([r[1] for r in gaps]))


def run_scene(res, base, scene, script, prepare):
    """script: the input, or a function of the number of ranks giving it"""
    out = {}
    for np in (1, 2, 4):
        d = os.path.join(base, "%s_np%d" % (scene, np))
        os.makedirs(d)
        prepare(d)
        rc, log = run_lmp(script(np) if callable(script) else script, d, nprocs=np, timeout=600)
        res.check(rc == 0, "%s: run on %d ranks" % (scene, np), log[-2000:] if rc != 0 else "")
        if rc == 0:
            out[np] = (read_dump(os.path.join(d, "traj.dump")), read_stress(os.path.join(d, "stress.txt")))
    return out


def main():
    res = Results()
    base = res.workdir("fiber_mpi_")
    out = run_scene(res, base, "rods", SCRIPT, lambda d: write_rods(os.path.join(d, "rods.data"), 60, 12.0, 0.05, 1.0, seed=7))
    compare(res, "rods", out, 12.0)
    out = run_scene(res, base, "contacts", CONTACTS,
                    lambda d: write_rods(os.path.join(d, "rods.data"), 120, 8.0, 0.05, 1.0, seed=3))
    compare(res, "contacts", out, 8.0)
    off = {}
    for name, script, np in (("contacts-newton-on", CONTACTS_1000, 1), ("contacts-newton-off", CONTACTS_NEWTON_OFF, 1),
                             ("contacts-newton-off", CONTACTS_NEWTON_OFF, 2)):
        d = os.path.join(base, "%s_np%d" % (name, np))
        os.makedirs(d)
        write_rods(os.path.join(d, "rods.data"), 120, 8.0, 0.05, 1.0, seed=3)
        rc, log = run_lmp(script, d, nprocs=np, timeout=600)
        res.check(rc == 0, "%s: run on %d ranks" % (name, np), log[-2000:] if rc != 0 else "")
        if rc == 0:
            off[(name, np)] = (read_dump(os.path.join(d, "traj.dump")), read_stress(os.path.join(d, "stress.txt")))
    if len(off) == 3:
        ref = off[("contacts-newton-on", 1)]
        for np in (1, 2):
            compare(res, "contacts", {1: ref, 2: off[("contacts-newton-off", np)]}, 8.0,
                    vs="newton_pair off on %d rank(s) vs newton on" % np)
    data = os.path.join(base, "fibers.data")
    write_fibers(data)
    for scheme, hinges in (("euler", "implicit"), ("ab2", "explicit")):
        steps = 2000 if hinges == "implicit" else 400
        dt_script = FIBERS.format(scheme=scheme, hinges=hinges, steps=steps)
        if hinges == "explicit":    # below the explicit twist limit of MODEL 7.1
            dt_script = dt_script.replace("timestep 0.01", "timestep 0.0002")
        scene = "fibers-%s" % hinges
        out = run_scene(res, base, scene, dt_script,
                        lambda d: os.symlink(data, os.path.join(d, "fibers.data")))
        compare(res, scene, out, 20.0)
    dense = os.path.join(base, "dense.data")
    write_fibers(dense, nl3=15)
    out = run_scene(res, base, "friction", FRICTION.format(steps=300, hinges="implicit", scheme="heun"),
                    lambda d: os.symlink(dense, os.path.join(d, "fibers.data")))
    compare(res, "friction", out, 20.0)
    if 1 in out:
        sig = out[1][1]
        res.check(min(r[8] for r in sig) > 0 and max(r[9] for r in sig) > 0,
                  "friction: sticking contacts at every output, sliding ones too", str([r[8:10] for r in sig]))
    floc_dir = os.path.join(base, "floc_build")
    os.makedirs(floc_dir)
    repo = os.path.join(os.path.dirname(__file__), "..", "..")
    subprocess.run([sys.executable, "-m", "lammps_fiber.build", "fibers", "--nseg", "5", "--rp", "75", "--nl3", "20",
                    "--zeta", "2", "--theta", "0.8", "--phi", "0.7", "--seed", "1", "-o",
                    os.path.join(floc_dir, "fibers.data")],
                   check=True, env=dict(os.environ, PYTHONPATH=os.path.join(repo, "python")), capture_output=True)
    rc, log = run_lmp(FLOC_BUILD, floc_dir, nprocs=1, timeout=600)
    res.check(rc == 0, "floc: built (strain 10, 1 rank)", log[-2000:] if rc != 0 else "")
    if rc == 0:
        out = run_scene(res, base, "floc", FLOC,
                        lambda d: os.symlink(os.path.join(floc_dir, "floc.restart"), os.path.join(d, "floc.restart")))
        compare(res, "floc", out, 20.0)
        for np, (traj, sig) in sorted(out.items()):
            # the largest joint gap before projection (a few 1e-6 here; its
            # round-off, ~1e-15, is that of positions ~10, so it is not part
            # of the relative comparison): the hard-case bound 1e-3 l
            check_joint_gaps(res, base, "floc", np)
            largest = min(r[7] for r in sig)
            res.check(largest > 400 and min(r[5] for r in sig) > 100,
                      "floc on %d ranks: one cluster of more than half the 800 segments, > 100 sticking contacts" % np,
                      "largest cluster %g, sticking %g" % (largest, min(r[5] for r in sig)))
        out = run_scene(res, base, "floc-substep", FLOC_SUBSTEP,
                        lambda d: os.symlink(os.path.join(floc_dir, "floc.restart"), os.path.join(d, "floc.restart")))
        compare(res, "floc-substep", out, 20.0)
        for np, (traj, sig) in sorted(out.items()):
            res.check(0 < sig[-1][8] < 200 and sig[-1][9] > 0 and sig[-1][10] > 0,
                      "floc-substep on %d ranks: some steps sub-stepped, some of them after the predictor, some "
                      "for their joints' drift, the others whole" % np,
                      "%g sub-stepped steps, %g after the predictor, %g for drift" % (sig[-1][8], sig[-1][9], sig[-1][10]))
            check_joint_gaps(res, base, "floc-substep", np)
    for dx, dt in ((0.65, 0.2), (0.55, 0.25), (0.60, 0.3), (0.595, 0.3)):
        scene = "overlap-%g-%g" % (dx, dt)
        out = run_scene(res, base, scene, OVERLAP.format(dt=dt, n=round(8 / dt)),
                        lambda d: write_two_rods(os.path.join(d, "two.data"), dx))
        compare(res, scene, out, 30.0)
        for np, (traj, sig) in sorted(out.items()):
            again = dt != 0.25    # whole steps taken again (counted by output 17)
            res.check(sig[-1][2] > 0 and (not again or sig[-1][3] > 0) and traj[1][2] < 14.925 - 0.015,
                      "%s on %d ranks: steps sub-stepped%s, the rods pushed apart" % (
                          scene, np, ", some taken again after a solve within or at the end of the step"
                          if again else ""),
                      "%g sub-stepped, %g taken again, z of rod 1 %.6f" % (sig[-1][2], sig[-1][3], traj[1][2]))
    repo = os.path.join(os.path.dirname(__file__), "..", "..")
    dense_floc = os.path.abspath(os.path.join(repo, "bench", "data", "floc_theta0.6.data"))
    out = run_scene(res, base, "dense-floc", DENSE_FLOC.format(data=dense_floc), lambda d: None)
    compare(res, "dense-floc", out, 20.0)
    check_kept_factors(res, base, "dense-floc", out)
    grids = {1: (1, 1), 2: (2, 1), 4: (2, 2)}
    out = run_scene(res, base, "dense-floc-moved",
                    lambda np: DENSE_FLOC_MOVED.format(data=dense_floc, px=grids[np][0], py=grids[np][1]), lambda d: None)
    compare(res, "dense-floc-moved", out, 20.0)
    check_kept_factors(res, base, "dense-floc-moved", out)
    res.finish()


def check_kept_factors(res, base, scene, out):
    """solves.txt: the means over the 100 steps of the step's last solve's
    factorisations and iterations. Most solves iterate on the kept factor
    (the pattern changes in a few), a few iterations each; and the same
    solves reuse the same factors on every number of ranks: the same
    factorisations, and the iterations within one over the 100 steps (0.01
    per step: a stop at the tolerance may fall on either side of it with the
    round-off of the ranks)"""
    solves = {np: read_stress(os.path.join(base, "%s_np%d" % (scene, np), "solves.txt")) for np in sorted(out)}
    for np, s in solves.items():
        res.check(len(s) == 1 and s[0][1] < 0.5 and s[0][2] > 1,
                  "%s on %d ranks: most solves iterate on a kept factor" % (scene, np),
                  "factorisations %g, iterations %g per solve" % tuple(s[0][1:3]) if s else "no output")
    if 1 in solves and len(solves[1]) == 1:
        for np in (2, 4):
            if np in solves and len(solves[np]) == 1:
                one, many = solves[1][0], solves[np][0]
                res.check(many[1] == one[1] and abs(many[2] - one[2]) < 0.0101,
                          "%s: the same kept factors on 1 and %d ranks" % (scene, np),
                          "factorisations %g and %g, iterations %g and %g per solve" % (one[1], many[1], one[2], many[2]))


if __name__ == "__main__":
    main()
