#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Tests of lammps_fiber.render: the PNG has the size asked for; a known
snapshot draws what it should (the segment's color where its spherocylinder
projects, background beyond its caps); clusters of touching fibers, also
through the sheared periodic boundary; the command line and its errors.
Prints 'N passed, M failed'."""

import os
import sys

from harness import PY, TMP, check, main, run_sub, test

import numpy as np

HEAD = ("id mol x y z radius c_orient[1] c_orient[2] c_orient[3] c_orient[4] v_shapex v_shapez "
        "c_contact[2] c_contact[3] c_contact[4]")
ALONG_X = (0.0, np.sqrt(0.5), 0.0, np.sqrt(0.5))     # (x y z w): e3 -> e1
ALONG_Y = (-np.sqrt(0.5), 0.0, 0.0, np.sqrt(0.5))    # e3 -> e2


def write_dump(path, segments, box=10.0, xz=0.0):
    """segments: (mol, x, y, z, radius, quat xyzw, length 2l, force)"""
    lo, hi = 0.0, box
    xlo_b, xhi_b = lo + min(0.0, xz), hi + max(0.0, xz)
    lines = ["ITEM: TIMESTEP", "7", "ITEM: NUMBER OF ATOMS", str(len(segments)),
             "ITEM: BOX BOUNDS xy xz yz pp pp pp", f"{xlo_b} {xhi_b} 0", f"{lo} {hi} {xz}", f"{lo} {hi} 0",
             "ITEM: ATOMS " + HEAD]
    for k, (mol, x, y, z, b, q, length, f) in enumerate(segments, 1):
        lines.append(" ".join(str(v) for v in (k, mol, x, y, z, b) + tuple(q) + (b, length, f, 0.0, 0.0)))
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return path


@test
def test_known_snapshot_pixels():
    import matplotlib.image
    from lammps_fiber import render
    path = write_dump(os.path.join(TMP, "one.dump"), [(1, 5.0, 5.0, 5.0, 0.5, ALONG_X, 4.0, 0.0)])
    snap = render.read_snapshot(path)
    check("the dump's axis: quaternion (x y z w) rotating e3 onto x", np.allclose(snap.p, [[1, 0, 0]], atol=1e-15))
    check("half-length = v_shapez / 2", snap.l[0] == 2.0 and snap.b[0] == 0.5)
    fig = render.render(snap, "fiber", "xz", size=(400, 300))
    png = os.path.join(TMP, "one.png")
    fig.savefig(png, dpi=100)
    img = matplotlib.image.imread(png)
    check("PNG of 400 x 300 pixels", img.shape[:2] == (300, 400), str(img.shape))
    ax = fig.axes[0]
    want = np.array(render.segment_colors(snap, "fiber")[0][0][:3])

    def pixel(x, z):
        px, py = ax.transData.transform((x, z))
        return img[int(round(300 - py)), int(round(px)), :3]
    inside = [(5.0, 5.0), (3.2, 5.0), (6.8, 5.2), (7.3, 5.0), (5.0, 5.4)]    # the caps reach x = 5 +- 2.5
    outside = [(7.9, 5.0), (2.1, 5.0), (5.0, 5.8), (5.0, 4.2)]
    check("the fiber's color where the spherocylinder projects (body and caps)",
          all(np.allclose(pixel(*p), want, atol=0.03) for p in inside),
          str([np.round(pixel(*p), 2).tolist() for p in inside]))
    check("background beyond the caps and the radius",
          all(np.allclose(pixel(*p), 1.0, atol=0.03) for p in outside),
          str([np.round(pixel(*p), 2).tolist() for p in outside]))
    fig3 = render.render(snap, "fiber", "3d", size=(320, 240))
    png3 = os.path.join(TMP, "one3d.png")
    fig3.savefig(png3, dpi=100)
    img3 = matplotlib.image.imread(png3)[:, :, :3]
    colored = np.sum(np.abs(img3 - want).max(axis=2) < 0.35)
    check("3d view: a PNG of 320 x 240 pixels with the fiber drawn in its (shaded) color",
          img3.shape[:2] == (240, 320) and colored > 100, f"{img3.shape}, {colored} pixels")


@test
def test_clusters():
    from lammps_fiber import render
    segs = [(1, 5.0, 5.0, 5.0, 0.1, ALONG_X, 2.0, 3.0),
            (2, 5.0, 5.0, 5.21, 0.1, ALONG_Y, 2.0, 3.0),     # crosses fiber 1 at gap 0.01
            (3, 5.0, 5.0, 8.0, 0.1, ALONG_X, 2.0, 0.0),      # alone
            (4, 5.0, 5.0, 5.5, 0.1, ALONG_Y, 2.0, 0.0)]      # gap 0.09 to fiber 2: > b/4
    snap = render.read_snapshot(write_dump(os.path.join(TMP, "clu.dump"), segs))
    idx, sizes = render.clusters(snap)
    check("touching fibers share a cluster, the others are alone",
          idx[0] == idx[1] and len({idx[0], idx[2], idx[3]}) == 3 and list(sizes) == [2, 1, 1], f"{idx} {sizes}")
    idx, _ = render.clusters(snap, gap=0.1)
    check("a larger gap links fiber 4 too", idx[0] == idx[1] == idx[3] != idx[2], str(idx))
    # across the sheared boundary: fiber 2 at z = 9.84 touches fiber 1 at z = 0.05 (gap 0.01)
    # through the image shifted by the tilt xz = 3 (without the tilt it would be 3 away)
    segs = [(1, 2.0, 5.0, 0.05, 0.1, ALONG_Y, 2.0, 0.0), (2, 5.0, 5.0, 9.84, 0.1, ALONG_X, 2.0, 0.0)]
    snap = render.read_snapshot(write_dump(os.path.join(TMP, "le.dump"), segs, xz=3.0))
    idx, _ = render.clusters(snap)
    check("contact through the Lees-Edwards boundary (tilt xz = 3)", idx[0] == idx[1], str(idx))
    check("box read from the bounds of a triclinic dump: lo 0, tilt 3",
          np.allclose(snap.lo, 0) and snap.h[2, 0] == 3.0 and snap.h[0, 0] == 10.0, f"{snap.lo} {snap.h}")


@test
def test_command_line():
    path = write_dump(os.path.join(TMP, "cli.dump"), [(1, 5.0, 5.0, 5.0, 0.2, ALONG_X, 2.0, 1.5),
                                                       (2, 2.0, 3.0, 4.0, 0.2, ALONG_Y, 2.0, 0.0)])
    out = os.path.join(TMP, "cli.png")
    for color in ("fiber", "cluster", "stress"):
        r = run_sub([PY, "-m", "lammps_fiber.render", path, "-o", out, "--color", color, "--size", "300", "200"])
        import matplotlib.image
        ok = r.returncode == 0 and os.path.isfile(out) and matplotlib.image.imread(out).shape[:2] == (200, 300)
        check(f"python3 -m lammps_fiber.render --color {color} writes a 300 x 200 PNG", ok, r.stderr[-300:])
        os.remove(out) if os.path.isfile(out) else None
    bad = os.path.join(TMP, "bad.dump")
    with open(path) as fh, open(bad, "w") as gh:
        gh.write(fh.read().replace("v_shapez", "v_len"))
    r = run_sub([PY, "-m", "lammps_fiber.render", bad])
    check("a dump without the recipe's columns: exit 2, the message names the column",
          r.returncode == 2 and "v_shapez" in r.stderr and "Traceback" not in r.stderr, r.stderr[-300:])


if __name__ == "__main__":
    sys.exit(main())
