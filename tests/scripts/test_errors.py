# SPDX-License-Identifier: GPL-2.0-only
"""Every bad argument of every FIBER style gives a LAMMPS ERROR that says what
was wrong (lmp_fiber run as a subprocess: LAMMPS exits on error). Also the
three ways to get the styles: start-up registration, 'plugin load', and
re-registration after 'clear'."""
import os

from fibertest import BUILD, Results, run_lmp

DATA = """FIBER error test

{n} atoms
1 atom types

0 10 xlo xhi
0 10 ylo yhi
0 10 zlo zhi
0 0 0 xy xz yz

Atoms # fiberseg

{atoms}
"""
GOOD_ATOM = "1 1 1 0.05 1.0 1 0 0 0 5 5 5"

HEAD = "units lj\natom_style fiberseg\nread_data {data}\n"
FIX = "fix move all fiber/inertialess eta0 1.0\n"

# (name, data-file atom lines or None for the good one, script body, expected text)
CASES = [
    ("radius <= 0", "1 1 1 0.0 1.0 1 0 0 0 5 5 5", "", "Atom 1 in the Atoms section has radius 0"),
    ("half-length < 0", "1 1 1 0.05 -2 1 0 0 0 5 5 5", "", "has half-length -2"),
    ("zero quaternion", "1 1 1 0.05 1.0 0 0 0 0 5 5 5", "", "has quaternion (0 0 0 0)"),
    ("too few columns", "1 1 1 0.05 1.0 1 0 0 5 5 5", "",
     "line 13: the Atoms line has 11 values; atom_style fiberseg needs 12 values (id fiber-ID type radius "
     "half-length qw qx qy qz x y z) or 15"),
    ("too many columns", "1 1 1 0.05 1.0 1 0 0 0 5 5 5 7 8", "", "line 13: the Atoms line has 14 values"),
    ("coordinate not finite", "1 1 1 0.05 1.0 1 0 0 0 5 nan 5", "", "line 13: y 'nan' of atom 1 is not a finite number"),
    ("coordinate far from the box", "1 1 1 0.05 1.0 1 0 0 0 5 5 -2e3", "",
     "line 13: position z = -2e3 of atom 1 is more than 100 box lengths from the box"),
    ("atom type not declared", "1 1 3 0.05 1.0 1 0 0 0 5 5 5", "",
     "atom type '3' of atom 1 is not allowed; the header declares 1 atom types (1..1)"),
    ("atoms missing", "1 1 1 0.05 1.0 1 0 0 0 5 5 5\n2 1 1 0.05 1.0 1 0 0 0 5 5 7".replace("\n2", "\n\n2"), "",
     "line 14: the Atoms line has 0 values; atom_style fiberseg needs 12 values"),
    ("second fix fiber/inertialess", None, FIX + "fix two all fiber/inertialess eta0 1.0\nrun 0\n",
     "Fix move fiber/inertialess and fix two fiber/inertialess both act on 1 segments (groups all and all overlap)"),
    ("missing eta0", None, "fix move all fiber/inertialess scheme ab2\n", "needs the keyword eta0"),
    ("negative eta0", None, "fix move all fiber/inertialess eta0 -1\n", "eta0 = -1 is not allowed"),
    ("non-numeric eta0", None, "fix move all fiber/inertialess eta0 abc\n", "Expected floating point parameter"),
    ("unknown scheme", None, "fix move all fiber/inertialess eta0 1 scheme rk9\n",
     "scheme rk9 is unknown; allowed: euler"),
    ("unknown reneighbor", None, "fix move all fiber/inertialess eta0 1 reneighbor always\n",
     "reneighbor always is unknown; allowed: flow"),
    ("unknown predictor", None, "fix move all fiber/inertialess eta0 1 predictor guess\n",
     "predictor guess is unknown; allowed: refine"),
    ("re_factor 0", None, "fix move all fiber/inertialess eta0 1 re_factor 0\n", "re_factor = 0 is not allowed"),
    ("re below 1", None, "fix move all fiber/inertialess eta0 1 re 0.5\n", "re = 0.5 is not allowed"),
    ("unknown fix keyword", None, "fix move all fiber/inertialess eta0 1 foo 2\n", "keyword foo is unknown"),
    ("keyword without value", None, "fix move all fiber/inertialess eta0\n", "keyword eta0 needs a value"),
    ("oblate segment", "1 1 1 0.9 1.0 1 0 0 0 5 5 5", FIX + "run 1\n", "gives spheroid aspect ratio r_e = 0.77"),
    # a step that would carry a segment past half the ghost cutoff: stopped
    # with the reason (instead of lost atoms later)
    ("unstable step", None, "comm_modify cutoff 2.0\nfix push all addforce 1e3 0 0\n" + FIX + "timestep 0.1\nrun 1\n",
     "segment 1 would move"),
    ("deform remap x", None, "fix d all deform 1 xz erate 1 remap x\n" + FIX + "run 1\n", "use fix deform with 'remap v'"),
    ("compute without integrator", None, "compute s all stress/slenderbody\nthermo_style custom c_s[1]\nrun 0\n",
     "needs fix fiber/inertialess"),
    ("compute rp", None, FIX + "compute s all stress/slenderbody rp 0.3\n", "rp = 0.3 is not allowed"),
    ("compute shear", None, FIX + "compute s all stress/slenderbody shear xx\n", "shear xx is not allowed"),
    ("compute keyword", None, FIX + "compute s all stress/slenderbody bar 1\n", "keyword bar is unknown"),
]

PAIR = "special_bonds lj 0.0 1.0 1.0\npair_style fiber/friction\n"
CASES += [
    ("pair cutoff", None, "pair_style fiber/friction cutoff -1\n", "cutoff = -1 is not allowed"),
    ("pair exclude", None, "pair_style fiber/friction exclude all\n", "exclude all is unknown"),
    ("pair keyword", None, "pair_style fiber/friction range 2\n", "keyword range is unknown"),
    ("pair_coeff args", None, PAIR + "pair_coeff * * 1.0\n", "Incorrect args for pair coefficients of fiber/friction"),
    ("negative F", None, PAIR + "pair_coeff * * -1 20\n", "force coefficient -1 is not allowed"),
    ("zero decay", None, PAIR + "pair_coeff * * 1 0\n", "decay coefficient 0 is not allowed"),
    ("mu_k above mu_s", None, PAIR + "pair_coeff * * 1 20 0 0.5\n", "need 0 <= mu_k <= mu_s"),
    ("friction with newton off", None, "newton off on\n" + PAIR + "pair_coeff * * 1 20 5\n" + FIX + "run 0\n",
     "with static friction (mu_s > 0) needs newton_pair on"),
    ("normal implicit with ab2", None, "special_bonds lj 0.0 1.0 1.0\npair_style fiber/friction normal implicit\n"
     "pair_coeff * * 1 20\nfix move all fiber/inertialess eta0 1 scheme ab2\nrun 0\n",
     "scheme ab2 cannot be used with pair fiber/friction normal implicit"),
    ("pair implicit_rate", None, "pair_style fiber/friction implicit_rate -1\n", "implicit_rate = -1 is not allowed"),
    ("pair friction_cutoff", None, "pair_style fiber/friction friction_cutoff 0\n", "friction_cutoff = 0 is not allowed"),
    ("pair normal", None, "pair_style fiber/friction normal soft\n", "normal soft is unknown; allowed: explicit"),
    ("negative mu_s", None, PAIR + "pair_coeff * * 1 20 -1\n", "mu_s = -1, mu_k = 0 are not allowed"),
    ("special bonds", None, "pair_style fiber/friction\npair_coeff * * 1 20\n" + FIX + "run 0\n",
     "needs special_bonds lj 0.0 1.0 1.0"),
    ("stress on a subgroup with contacts", None, PAIR + "pair_coeff * * 1 20\n" + FIX +
     "group g id 1\ncompute s g stress/slenderbody\nrun 0\n", "needs group all"),
    ("contact/atom without the pair", None, "compute c all fiber/contact/atom\n" + FIX + "run 0\n",
     "needs pair_style fiber/friction"),
    ("contact/atom arguments", None, "compute c all fiber/contact/atom 3\n", "takes no arguments"),
    ("scaled law without shear", None, PAIR + "pair_coeff * * scaled 900 20\n" + FIX + "run 0\n",
     "the box is not deforming"),
    ("substep 0", None, "fix move all fiber/inertialess eta0 1 substep 0\n", "substep 0 is not allowed"),
    ("substep word", None, "fix move all fiber/inertialess eta0 1 substep yes\n", "Expected floating point"),
    ("substep with ab2", None, PAIR + "pair_coeff * * 1 20 5\nfix move all fiber/inertialess eta0 1 scheme ab2 "
     "substep 2\nrun 0\n", "substep needs scheme heun or euler"),
    ("substep without the pair", None, "fix move all fiber/inertialess eta0 1 scheme heun substep 2\nrun 0\n",
     "use pair_style fiber/friction alone"),
    ("substep with a force fix", None, PAIR + "pair_coeff * * 1 20 5\nfix push all addforce 1 0 0\n"
     "fix move all fiber/inertialess eta0 1 scheme heun substep 2\nrun 0\n", "fix push (addforce) adds forces"),
    ("drift 0", None, "fix move all fiber/inertialess eta0 1 substep 2 drift 0\n", "drift 0 is not allowed"),
    ("reuse_factor 0", None, "fix move all fiber/inertialess eta0 1 reuse_factor 0\n", "reuse_factor 0 is not allowed"),
    ("reuse_factor 1", None, "fix move all fiber/inertialess eta0 1 reuse_factor 1\n", "reuse_factor 1 is not allowed"),
    ("reuse_factor word", None, "fix move all fiber/inertialess eta0 1 reuse_factor yes\n", "Expected floating point"),
    ("drift without substep", None, "fix move all fiber/inertialess eta0 1 drift 5e-4\n",
     "drift takes a step again in sub-steps and needs the keyword substep"),
    ("drift without joints", None, PAIR + "pair_coeff * * 1 20 5\nfix move all fiber/inertialess eta0 1 scheme heun "
     "substep 2 drift 5e-4\nrun 0\n", "needs scheme heun or euler (this fix has heun) and a fix fiber/joint (there is none)"),
    # fix deform styles whose rate LAMMPS sets only at the end of a step (or never): the flow would lag or miss it
    ("deform trate", None, "fix flow all deform 1 x trate 0.1 remap v\n" + FIX + "run 1\n",
     "fix flow deform has x trate, whose rate it sets at the end of each step only"),
    ("deform volume", None, "fix flow all deform 1 x erate 0.5 y volume z volume remap v\n" + FIX + "run 1\n",
     "fix flow deform has y volume, whose rate it sets at the end of each step only (volume: never)"),
    ("deform wiggle", None, "fix flow all deform 1 xz wiggle 0.5 10 remap v\n" + FIX + "run 1\n", "has xz wiggle"),
    ("deform variable", None, "variable d equal 0\nvariable r equal 0\nfix flow all deform 1 x variable v_d v_r remap v\n"
     + FIX + "run 1\n", "has x variable"),
    ("deform trate before a scaled law", None, PAIR + "pair_coeff * * scaled 900 20\nfix flow all deform 1 x trate 0.1 "
     "remap v\n" + FIX + "run 1\n", "has x trate"),
    ("run_style respa", None, "run_style respa 2 2\n" + FIX + "run 1\n", "run_style respa does not call them"),
    ("timestep 0", None, "timestep 0\n" + FIX + "run 1\n", "needs a timestep > 0 (it is 0)"),
    ("negative timestep", None, "timestep -0.001\n" + FIX + "run 1\n", "needs a timestep > 0 (it is -0.001)"),
]

WRONG_STYLE = [
    ("pair on atom_style atomic", "pair_style fiber/friction\npair_coeff * * 1 20\nrun 0\n",
     "requires atom_style fiberseg"),
    ("fix on atom_style atomic", "fix move all fiber/inertialess eta0 1\nrun 0\n", "requires atom_style fiberseg"),
    ("compute on atom_style atomic", "compute s all stress/slenderbody\nthermo_style custom c_s[1]\nrun 0\n",
     "requires atom_style fiberseg"),
]


def chain_data(d, fibers, bonds, gap=0.0, name="data.chain"):
    """segments along z (halflen 1, radius 0.05) touching end to end; fibers[k]
    is the fiber ID of segment k+1; bonds are (i, j) pairs"""
    lines = ["%d %d 1 0.05 1.0 1 0 0 0 5 5 %.17g" % (k + 1, f, 2.0 + (2.0 + gap) * k) for k, f in enumerate(fibers)]
    path = os.path.join(d, name)
    with open(path, "w") as f:
        f.write("FIBER joint error test\n\n%d atoms\n%d bonds\n1 atom types\n1 bond types\n\n"
                "0 20 xlo xhi\n0 20 ylo yhi\n0 20 zlo zhi\n0 0 0 xy xz yz\n\nAtoms # fiberseg\n\n%s\n"
                % (len(fibers), len(bonds), "\n".join(lines)))
        if bonds:
            f.write("\nBonds\n\n" + "\n".join("%d 1 %d %d" % (b + 1, i, j) for b, (i, j) in enumerate(bonds)) + "\n")
    return path


JHEAD = "units lj\natom_style fiberseg\nbond_style zero\nread_data {data}\nbond_coeff *\ncomm_modify cutoff 12\n"
EULER = "fix move all fiber/inertialess eta0 1.0 scheme euler\n"
JOINT_CASES = [
    ("joint without integrator", "fix j all fiber/joint kappa 1\nrun 0\n", "needs fix fiber/inertialess"),
    # a bound the sub-steps cannot reach: a straight fiber released towards a bent shape at a large step
    ("drift out of reach", PAIR + "pair_coeff * * 1 20 5\nfix move all fiber/inertialess eta0 1 scheme euler substep 2 "
     "drift 1e-20\nfix j all fiber/joint kappa 50 shape 0.6 0\ntimestep 0.01\nrun 5\n",
     "the drift bound 1e-20 would take more than 1000 sub-steps to reach"),
    ("implicit hinges with ab2", "fix move all fiber/inertialess eta0 1 scheme ab2\nfix j all fiber/joint kappa 1\nrun 0\n",
     "hinges implicit needs fix fiber/inertialess scheme heun or euler"),
    ("no stiffness", EULER + "fix j all fiber/joint twist 0.5\n", "needs a stiffness: seff, kappa, ei or rigid"),
    ("stiffness twice", EULER + "fix j all fiber/joint kappa 1 seff 2\n", "give the stiffness once"),
    ("negative kappa", EULER + "fix j all fiber/joint kappa -1\n", "kappa = -1 is not allowed"),
    ("zero twist ratio", EULER + "fix j all fiber/joint kappa 1 twist 0\n", "twist = 0 is not allowed"),
    ("bad shape", EULER + "fix j all fiber/joint kappa 1 shape 4 0\n", "shape 4 0 is not allowed"),
    ("unknown hinges", EULER + "fix j all fiber/joint kappa 1 hinges soft\n", "hinges soft is unknown"),
    ("rigid explicit", EULER + "fix j all fiber/joint rigid hinges explicit\n", "rigid needs hinges implicit"),
    ("unknown joint keyword", EULER + "fix j all fiber/joint kappa 1 spring 3\n", "keyword spring is unknown"),
    ("rigid with a shape", EULER + "fix j all fiber/joint rigid shape 0.3 0\n", "a shape theta phi needs a finite stiffness"),
    ("joint fix on a subgroup", EULER + "group two id 1 2\nfix j two fiber/joint kappa 1\nrun 0\n",
     "jointed segment 3 is not in the group of fix j"),
    ("seff without deform", EULER + "fix j all fiber/joint seff 0.05\nrun 0\n", "seff needs the shear rate"),
]


def loop_data(d):
    """three segments closing a triangle of side 2: a geometrically closed loop"""
    import math
    from fibertest import quat_from_axis
    v = [(5.0, 5.0, 5.0), (7.0, 5.0, 5.0), (6.0, 5.0 + math.sqrt(3.0), 5.0)]
    lines = []
    for k in range(3):
        a, b = v[k], v[(k + 1) % 3]
        p = [(b[i] - a[i]) / 2.0 for i in range(3)]
        c = [(a[i] + b[i]) / 2.0 for i in range(3)]
        q = quat_from_axis(p)
        lines.append("%d 1 1 0.05 1.0 %.17g %.17g %.17g %.17g %.17g %.17g %.17g" % ((k + 1,) + tuple(q) + tuple(c)))
    path = os.path.join(d, "data.loop")
    with open(path, "w") as f:
        f.write("loop\n\n3 atoms\n3 bonds\n1 atom types\n1 bond types\n\n0 20 xlo xhi\n0 20 ylo yhi\n0 20 zlo zhi\n"
                "0 0 0 xy xz yz\n\nAtoms # fiberseg\n\n%s\n\nBonds\n\n1 1 1 2\n2 1 2 3\n3 1 3 1\n" % "\n".join(lines))
    return path


def write_data(d, atoms):
    path = os.path.join(d, "data.test")
    with open(path, "w") as f:
        f.write(DATA.format(n=len(atoms.splitlines()), atoms=atoms))
    return path


def expect_error(res, name, script, expected, d, env=None, nprocs=1):
    rc, log = run_lmp(script, d, env=env, timeout=60, nprocs=nprocs)
    ok = rc is not None and rc != 0 and "ERROR" in log and expected in log
    res.check(ok, "error: " + name, "rc=%s, wanted %r in:\n%s" % (rc, expected, log[-800:]))


def main():
    res = Results()
    d = res.workdir("fiber_err_")
    for name, atoms, body, expected in CASES:
        data = write_data(d, atoms or GOOD_ATOM)
        expect_error(res, name, HEAD.format(data=data) + body, expected, d)
    with open(os.path.join(d, "data.atomic"), "w") as f:
        f.write("atomic\n\n1 atoms\n1 atom types\n\n0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n\n"
                "Masses\n\n1 1\n\nAtoms # atomic\n\n1 1 5 5 5\n")
    for name, body, expected in WRONG_STYLE:
        expect_error(res, name, "units lj\natom_style atomic\nread_data data.atomic\n" + body, expected, d)

    # fix fiber/joint: arguments, then topology of the data file
    good = chain_data(d, [1, 1, 1], [(1, 2), (2, 3)])
    for name, body, expected in JOINT_CASES:
        expect_error(res, name, JHEAD.format(data=good) + body, expected, d)
    run = EULER + "fix j all fiber/joint kappa 1\nrun 0\n"
    topo = [
        ("joint across fibers", chain_data(d, [1, 2], [(1, 2)], name="d1"), "joins fiber 1 to fiber 2"),
        ("branch", chain_data(d, [1, 1, 1], [(1, 2), (1, 3)], name="d2"), "has 2 joints to following segments"),
        ("three neighbours", chain_data(d, [1, 1, 1, 1], [(1, 2), (3, 2), (4, 2)], name="d3"), "is joined to 3 segments"),
        ("loop", loop_data(d), "form a loop"),
        ("open joint", chain_data(d, [1, 1], [(1, 2)], gap=0.5, name="d5"), "joint 1 -> 2 is open by 0.5"),
        ("unjoined segment in a fiber", chain_data(d, [1, 1, 1], [(1, 2)], name="d6"), "only 2 of them are joined"),
        ("bond to a missing atom", chain_data(d, [1, 1], [(1, 5)], name="d7"),
         "line 20: bond 1 joins atom 5, which is not in the Atoms section"),
    ]
    for name, data, expected in topo:
        expect_error(res, name, JHEAD.format(data=data) + run, expected, d)
    # delete_atoms (bond yes) leaves the 1-2 lists of the deleted segments' partners as they were: fix
    # fiber/joint builds them again, so a fiber without its last segment is a shorter fiber, and one
    # without a middle segment is in two pieces (said as such, not as a bond that points the wrong way)
    three = chain_data(d, [1, 1, 1], [(1, 2), (2, 3)], name="d8")
    rc, log = run_lmp(JHEAD.format(data=three) + run + "group last id 3\ndelete_atoms group last bond yes\nrun 0\n", d)
    res.check(rc == 0 and log.count("Loop time") == 2, "delete_atoms of a fiber's last segment: a shorter fiber",
              log[-800:])
    four = chain_data(d, [1, 1, 1, 1], [(1, 2), (2, 3), (3, 4)], name="d9")
    expect_error(res, "delete_atoms of a fiber's middle segment", JHEAD.format(data=four) + run +
                 "group mid id 2\ndelete_atoms group mid bond yes\nrun 0\n", "fiber 1 has 3 segments but only", d)
    expect_error(res, "newton bond off", JHEAD.format(data=good).replace("bond_style zero", "newton on off\nbond_style zero")
                 + run, "needs newton_bond on", d)
    # each fiber is solved by the rank of its middle segment: one rank needs
    # no ghosts of it, more ranks need the reach of the fiber from its middle
    # (4 for five segments of length 2), raised by the fix unless set
    five = chain_data(d, [1] * 5, [(k, k + 1) for k in range(1, 5)], name="d7")
    rc, log = run_lmp(JHEAD.format(data=five).replace("comm_modify cutoff 12", "comm_modify cutoff 1") + run, d)
    res.check(rc == 0 and "Loop time" in log, "one rank: a fiber needs no ghost cutoff", log[-800:])
    expect_error(res, "communication cutoff shorter than half the fiber on 2 ranks",
                 JHEAD.format(data=five).replace("comm_modify cutoff 12", "comm_modify cutoff 1.5") + run,
                 "communication cutoff 1.5 is shorter than the reach of the longest fiber from its middle segment (4)",
                 d, nprocs=2)
    rc, log = run_lmp(JHEAD.format(data=five).replace("comm_modify cutoff 12\n", "") + run, d, nprocs=2)
    res.check(rc == 0 and "communication cutoff set to 4.04" in log and "Loop time" in log,
              "2 ranks: the cutoff is raised to the reach of the fiber", log[-800:])

    # pair_coeff ... file FILE SET
    pot = HEAD.format(data=write_data(d, GOOD_ATOM)) + "special_bonds lj 0.0 1.0 1.0\npair_style fiber/friction\n"
    with open(os.path.join(d, "bad.fiber"), "w") as f:
        f.write("# DATE: 2024-01-01\ncut scaled 900 20 0.5 20 0\nlaw squared 900 20 1 20 0\n"
                "mu scaled 900 20 1 1 2\n")
    with open(os.path.join(d, "short.fiber"), "w") as f:
        f.write("# DATE: 2024-01-01\nlong scaled 900 20 1 0 0\nshort scaled 900 20 1\n")
    with open(os.path.join(d, "word.fiber"), "w") as f:
        f.write("# DATE: 2024-01-01\nword scaled 900 x 1 0 0\n")
    for name, coeff, expected in [
            ("unknown set", "file switzer2003.fiber paper",
             "has no set paper; its sets: switzer2003, switzer2003_frictionless"),
            ("a directory as the file", "file " + d + " paper", "holds no sets (is it an empty file or a directory?)"),
            ("missing file", "file none.fiber switzer2003", "cannot open pair fiber/friction potential file none.fiber"),
            ("file without set", "file switzer2003.fiber", "'file' takes a file, a set name"),
            ("unknown keyword after the set", "file switzer2003.fiber switzer2003 mu 3", "keyword mu is unknown"),
            ("cutoff not the style's", "file bad.fiber cut", "set cut: h_c = 0.5 is not the gap cutoff"),
            ("unknown law", "file bad.fiber law", "set law: law squared is unknown"),
            ("mu_k > mu_s", "file bad.fiber mu", "set mu: mu_s = 1, mu_k = 2 are not allowed"),
            ("entry cut short", "file short.fiber long", "Incorrect format in pair fiber/friction potential file"),
    ]:
        expect_error(res, "pair_coeff " + name, pot + "pair_coeff * * " + coeff + "\n", expected, d)
    expect_error(res, "pair_coeff not a number", pot + "pair_coeff * * file word.fiber word\n",
                 "Not a valid floating-point number: 'x'", d)

    # ways to get the styles
    data = write_data(d, GOOD_ATOM)
    run = HEAD.format(data=data) + FIX + "run 10\n"
    noauto = {"FIBER_NO_AUTOREGISTER": "1"}
    expect_error(res, "no styles without registration", run, "Unrecognized atom style 'fiberseg'", d, env=noauto)
    lib = os.path.abspath(os.path.join(BUILD, "libfiber.so"))
    rc, log = run_lmp("plugin load %s\nplugin list\n" % lib + run, d, env=noauto)
    res.check(rc == 0 and "fix style plugin fiber/inertialess" in log and "Loop time" in log,
              "plugin load libfiber.so in lmp_fiber", log[-1500:])
    rc, log = run_lmp(run + "write_restart r.restart\nclear\nread_restart r.restart\n" + FIX + "run 10\n", d)
    res.check(rc == 0 and log.count("Loop time") == 2, "clear + read_restart re-registers", log[-1500:])
    rc, log = run_lmp(run + "clear\nfiber_register\n" + run, d)
    res.check(rc == 0 and log.count("Loop time") == 2, "clear + fiber_register + atom_style", log[-1500:])
    res.finish()


if __name__ == "__main__":
    main()
