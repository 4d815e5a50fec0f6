#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Seeded fuzz test of bad input: mutants of a valid fiberseg data file
(columns dropped or added, lines cut, deleted, repeated or swapped, numbers
replaced by 1e308, nan, text, ..., counts changed, bonds to missing atoms)
and of a valid input script (arguments replaced, words and lines dropped or
repeated). Every mutant runs in its own lmp_fiber with a timeout and must end
either cleanly or with an ERROR line: never a signal, a hang, or nan in the
thermo output. Prints 'N passed, M failed'.

    FIBER_BUILD_DIR=build /usr/bin/python3 tests/scripts/test_fuzz.py [--seed S] [--data N] [--inputs N]
"""
import argparse
import concurrent.futures
import os
import random
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fibertest import LMP, Results  # noqa: E402

LMP = os.path.abspath(LMP)

# a singleton Open MPI start without the network stack: 0.2 s instead of 0.6 s
FAST_MPI = {"OMPI_MCA_ess_singleton_isolated": "1", "OMPI_MCA_btl": "self", "OMPI_MCA_pml": "ob1",
            "OMPI_MCA_osc": "^ucx", "OMPI_MCA_mtl": "^ofi", "OMP_NUM_THREADS": "1"}
TIMEOUT = 30

# three jointed fibers, one across the periodic boundary
BASE_ATOMS = """\
1 1 1 0.1 1.0 0.7071067811865476 0 0.7071067811865475 0 1.6 3.98 3.0 0 0 0
2 1 1 0.1 1.0 0.6991667342497079 0.1056687168399356 0.6991667342497078 -0.1056687168399356 3.558 3.688 3.0 0 0 0
3 1 1 0.1 1.0 0.6755249097756645 0.2089643421078832 0.6755249097756644 -0.2089643421078831 5.339 2.828 3.0 0 0 0
4 2 1 0.1 1.0 0.7071067811865476 -0.7071067811865475 0 0 3.45 1.4 4.2 0 0 0
5 2 1 0.1 1.0 0.7071067811865476 -0.7071067811865475 0 0 3.45 3.4 4.2 0 0 0
6 2 1 0.1 1.0 0.7071067811865476 -0.7071067811865475 0 0 3.45 5.4 4.2 0 0 0
7 3 1 0.1 1.0 1 0 0 0 6.5 1.0 5.0 0 0 0
8 3 1 0.1 1.0 1 0 0 0 6.5 1.0 0.0 0 0 1
9 3 1 0.1 1.0 1 0 0 0 6.5 1.0 2.0 0 0 1
"""
BASE_VEL = "".join(f"{i} 0 0 0 0 0 0 0 0 0 0\n" for i in range(1, 10))
BASE_BONDS = "1 1 1 2\n2 1 2 3\n3 1 4 5\n4 1 5 6\n5 1 7 8\n6 1 8 9\n"
BASE_DATA = ("fuzz base: three fibers of three segments\n\n9 atoms\n6 bonds\n1 atom types\n1 bond types\n\n"
             "0 7 xlo xhi\n0 7 ylo yhi\n0 7 zlo zhi\n0 0 0 xy xz yz\n\n"
             f"Atoms # fiberseg\n\n{BASE_ATOMS}\nVelocities\n\n{BASE_VEL}\nBonds\n\n{BASE_BONDS}")

READER = """\
units           lj
atom_style      fiberseg
bond_style      zero
read_data       {data}
bond_coeff      *
special_bonds   lj 0.0 1.0 1.0
comm_modify     cutoff 7
pair_style      fiber/friction
pair_coeff      * * 20.0 100.0
timestep        0.001
fix             flow all deform 1 xz erate 1.0 remap v
fix             move all fiber/inertialess eta0 1.0 scheme euler
fix             joint all fiber/joint kappa 1.0
compute         sig all stress/slenderbody
thermo_style    custom step c_sig[7] f_move[2]
thermo          1
run             3
"""

BAD_NUMBERS = ["1e308", "-1e308", "nan", "inf", "-inf", "0", "-1", "1e20", "abc", "2.5", "-0", "1e-308",
               "99999", "3x"]


def mutate_data(rng, text):
    lines = text.split("\n")
    k = rng.randrange(len(lines))
    op = rng.randrange(10)
    words = lines[k].split()
    if op == 0 and words:                                   # drop a column
        del words[rng.randrange(len(words))]
        lines[k] = " ".join(words)
    elif op == 1 and words:                                 # add a column
        words.insert(rng.randrange(len(words) + 1), rng.choice(BAD_NUMBERS))
        lines[k] = " ".join(words)
    elif op == 2:                                           # cut the file
        return "\n".join(lines[:k])
    elif op == 3:                                           # cut inside a line
        cut = sum(len(x) + 1 for x in lines[:k]) + rng.randrange(len(lines[k]) + 1)
        return text[:cut]
    elif op == 4:
        del lines[k]
    elif op == 5:
        lines.insert(k, lines[k])
    elif op == 6:
        j = rng.randrange(len(lines))
        lines[k], lines[j] = lines[j], lines[k]
    elif op == 7 and words:                                 # a number replaced
        words[rng.randrange(len(words))] = rng.choice(BAD_NUMBERS)
        lines[k] = " ".join(words)
    elif op == 8:                                           # a header count changed
        m = [i for i, ln in enumerate(lines[:12]) if re.match(r"^\d+ (atoms|bonds)", ln)]
        i = rng.choice(m)
        n, rest = lines[i].split(" ", 1)
        lines[i] = f"{int(n) + rng.choice([-1, 1, 5, -9])} {rest}"
    else:                                                   # a bond to another atom
        b = [i for i, ln in enumerate(lines) if re.match(r"^\d+ 1 \d+ \d+$", ln)]
        i = rng.choice(b)
        w = lines[i].split()
        w[rng.choice([2, 3])] = rng.choice(["0", "10", "99", "-3", w[2]])
        lines[i] = " ".join(w)
    return "\n".join(lines)


INPUT = READER.format(data="data.base").replace("run             3", "run             5")


def mutate_input(rng, text):
    lines = [ln for ln in text.split("\n") if ln.strip()]
    k = rng.randrange(len(lines))
    words = lines[k].split()
    op = rng.randrange(5)
    if op == 0 and len(words) > 1:
        i = rng.randrange(1, len(words))
        # keep runs short: only the run length itself is not fuzzed to huge values
        words[i] = rng.choice(["2", "-1", "0"] if words[0] == "run" else BAD_NUMBERS + ["all", "*", "xz"])
    elif op == 1 and len(words) > 1:
        del words[rng.randrange(1, len(words))]
    elif op == 2:
        del lines[k]
        return "\n".join(lines) + "\n"
    elif op == 3:
        j = rng.randrange(len(lines))
        lines.insert(j, lines[k])
        return "\n".join(lines) + "\n"
    else:
        j = rng.randrange(len(lines))
        lines[k], lines[j] = lines[j], lines[k]
        return "\n".join(lines) + "\n"
    lines[k] = " ".join(words)
    return "\n".join(lines) + "\n"


def run_case(workdir, name, script, data=None):
    """(name, verdict or None if fine, log tail)"""
    d = os.path.join(workdir, name)
    os.makedirs(d)
    if data is not None:
        with open(os.path.join(d, "data.mut"), "w") as f:
            f.write(data)
    with open(os.path.join(d, "data.base"), "w") as f:
        f.write(BASE_DATA)
    with open(os.path.join(d, "in.fuzz"), "w") as f:
        f.write(script)
    try:
        p = subprocess.run([LMP, "-in", "in.fuzz", "-log", "none", "-nocite"], cwd=d, capture_output=True,
                           text=True, timeout=TIMEOUT, env=dict(os.environ, **FAST_MPI),
                           stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return name, f"hang (no end after {TIMEOUT} s)", ""
    out = p.stdout + p.stderr
    if p.returncode < 0 or p.returncode > 1:
        return name, f"crash (exit status {p.returncode})", out[-1500:]
    if p.returncode == 1 and "ERROR" not in out:
        return name, "exit status 1 without an ERROR line", out[-1500:]
    if p.returncode == 0 and re.search(r"\b(nan|inf)\b", out.split("Step", 1)[-1], re.IGNORECASE):
        return name, "nan or inf in the thermo output", out[-1500:]
    return name, None, out[-300:]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=2024)
    ap.add_argument("--data", type=int, default=80, help="data-file mutants")
    ap.add_argument("--inputs", type=int, default=40, help="input-script mutants")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    res = Results()
    work = res.workdir("fiber_fuzz_")
    cases = [("base", READER.format(data="data.base"), None)]
    for k in range(a.data):
        cases.append((f"data{k:03d}", READER.format(data="data.mut"), mutate_data(rng, BASE_DATA)))
    for k in range(a.inputs):
        cases.append((f"input{k:03d}", mutate_input(rng, INPUT), None))
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(lambda c: run_case(work, *c), cases))
    errors = 0
    for name, verdict, tail in results:
        if name == "base":
            res.check(verdict is None and "ERROR" not in tail, "the unmutated data file and input run", tail)
            continue
        errors += "ERROR" in tail
        if verdict:
            res.check(False, f"mutant {name}", f"{verdict}; files in {os.path.join(work, name)}\n{tail}")
    res.check(True, f"{len(cases) - 1} mutants (seed {a.seed}) ended cleanly or with an ERROR line "
                    f"({errors} with ERROR)")
    # the three failures of the stock reader that the data checks catch
    known = [("missing Atoms column", BASE_DATA.replace("0.1 1.0 1 0 0 0 6.5 1.0 5.0", "0.1 1.0 1 0 0 6.5 1.0 5.0"),
              "line 21: the Atoms line has 14 values"),
             ("Bonds section cut short", BASE_DATA[:BASE_DATA.rindex("5 1 7 8")],
              "ends after line 42: the Bonds section has 4 lines, the header declares 6"),
             ("coordinate 1e308", BASE_DATA.replace("6.5 1.0 5.0", "6.5 1e308 5.0"),
              "position y = 1e308 of atom 7 is more than 100 box lengths from the box")]
    for name, data, want in known:
        _, verdict, tail = run_case(work, name.replace(" ", "_"), READER.format(data="data.mut"), data)
        res.check(verdict is None and "ERROR" in tail and want in tail, f"{name}: ERROR naming the line", tail)
    res.finish()


if __name__ == "__main__":
    main()
