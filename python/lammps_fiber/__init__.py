# SPDX-License-Identifier: GPL-2.0-only
"""FIBER for Python: a LAMMPS instance with the FIBER styles registered.

    import lammps_fiber
    L = lammps_fiber.lammps(cmdargs=["-log", "none", "-screen", "none"])
    L.commands_string("atom_style fiberseg\\n...")

``lammps_fiber.lammps(*args, **kwargs)`` passes its arguments unchanged to
``lammps.lammps`` (Debian's python3-lammps, only importable by /usr/bin/python3)
and then registers the FIBER styles (atom_style fiberseg, fix
fiber/inertialess, compute stress/slenderbody, the fiber_register command) by
calling ``int fiber_register_lammps(void *lmp)`` of libfiber.so with the
object's ``.lmp`` handle. As a convenience, a list given as the only
positional argument is taken as ``cmdargs`` (``lammps.lammps`` would read it
as the library name suffix and fail).

libfiber.so is looked up in this order (see ``library_path()``):
  1. the environment variable FIBER_LIBRARY (path of the .so),
  2. $FIBER_BUILD_DIR/libfiber.so,
  3. an installed package (cmake --install): <prefix>/lib/libfiber.so,
  4. <repository>/build/libfiber.so, relative to this package's file.
A variable that is set but points at nothing is an error, not a reason to try
the next place.

Sub-modules: ``lammps_fiber.build`` (data-file builders, also a command-line
tool), ``lammps_fiber.analysis`` (theory and post-processing; numpy only).
"""

import ctypes
import os

__all__ = ["lammps", "register", "library_path", "load_library", "extract_fiber", "FIBER_FIELDS",
           "installed_dir", "FiberLibraryError"]
__version__ = "0.1.0"

_LIBNAME = "libfiber.so"
_lib = None          # the loaded libfiber (ctypes.CDLL), once loaded
_lib_path = None


class FiberLibraryError(RuntimeError):
    """libfiber.so could not be found, loaded or used."""


def _repo_root():
    # <repo>/python/lammps_fiber/__init__.py -> <repo>
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.dirname(os.path.dirname(here))


def installed_dir(kind):
    """Directory 'lib', 'bin' or 'potentials' of the installed FIBER this package
    belongs to (cmake --install writes _installed.py), or None in a source tree."""
    try:
        from . import _installed
    except ImportError:
        return None
    rel = {"lib": _installed.LIBDIR, "bin": _installed.BINDIR, "potentials": _installed.POTENTIALS}[kind]
    return os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), rel))


def library_path():
    """Absolute path of libfiber.so: FIBER_LIBRARY, else $FIBER_BUILD_DIR/libfiber.so,
    else that of the installed FIBER, else <repo>/build/libfiber.so. An environment variable that is set must be
    right (no silent fall-back to another build); FiberLibraryError says what
    was looked for and how to fix it."""
    env = os.environ.get("FIBER_LIBRARY")
    if env:
        path = os.path.abspath(os.path.expanduser(env))
        if os.path.isfile(path):
            return path
        # an explicit setting that is wrong is an error, not a reason to fall back
        raise FiberLibraryError(
            f"FIBER_LIBRARY={env!r} is not a file. Set FIBER_LIBRARY to the path of "
            f"{_LIBNAME} (built by 'cmake --build <build dir>'), or unset it to use "
            f"{os.path.join(_repo_root(), 'build', _LIBNAME)}.")
    bdir = os.environ.get("FIBER_BUILD_DIR")
    if bdir:
        path = os.path.abspath(os.path.join(os.path.expanduser(bdir), _LIBNAME))
        if os.path.isfile(path):
            return path
        raise FiberLibraryError(
            f"FIBER_BUILD_DIR={bdir!r} holds no {_LIBNAME} ({path} is not a file). Build "
            f"there ('cmake --build {bdir}'), point FIBER_BUILD_DIR at the build directory, "
            f"or set FIBER_LIBRARY to the path of {_LIBNAME}.")
    inst = installed_dir("lib")
    if inst:
        path = os.path.join(inst, _LIBNAME)
        if os.path.isfile(path):
            return path
        raise FiberLibraryError(f"the installed lammps_fiber expects {path}, which does not exist; "
                                f"install FIBER again (cmake --install <build> --prefix <prefix>) or "
                                f"set FIBER_LIBRARY to the path of {_LIBNAME}.")
    path = os.path.join(_repo_root(), "build", _LIBNAME)
    if os.path.isfile(path):
        return path
    raise FiberLibraryError(
        f"{_LIBNAME} not found: {path} does not exist and neither FIBER_LIBRARY nor "
        f"FIBER_BUILD_DIR is set. Build it with "
        f"'cmake -S {_repo_root()} -B {os.path.join(_repo_root(), 'build')} && "
        f"cmake --build {os.path.join(_repo_root(), 'build')}', or set FIBER_LIBRARY "
        f"to the path of {_LIBNAME}.")


def load_library(path=None):
    """Load libfiber.so (RTLD_GLOBAL, once per process) and return the ctypes.CDLL."""
    global _lib, _lib_path
    if path is None:
        if _lib is not None:
            return _lib
        path = library_path()
    path = os.path.abspath(path)
    if _lib is not None and path == _lib_path:
        return _lib
    try:
        lib = ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
    except OSError as exc:
        raise FiberLibraryError(f"could not load {path}: {exc}") from exc
    try:
        fn = lib.fiber_register_lammps
    except AttributeError as exc:
        raise FiberLibraryError(
            f"{path} does not export fiber_register_lammps; is it a FIBER build?") from exc
    fn.argtypes = [ctypes.c_void_p]
    fn.restype = ctypes.c_int
    ext = getattr(lib, "fiber_extract_atom", None)
    if ext is not None:
        ext.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_int),
                        ctypes.POINTER(ctypes.c_int)]
        ext.restype = ctypes.c_void_p
    _lib, _lib_path = lib, path
    return lib


def _handle(lmp):
    h = getattr(lmp, "lmp", None)
    if isinstance(h, ctypes.c_void_p):
        h = h.value
    if not h:
        raise FiberLibraryError("the lammps object has no open LAMMPS instance (.lmp is NULL)")
    return h


def register(lmp):
    """Register the FIBER styles with an existing lammps.lammps object; returns it."""
    rc = load_library().fiber_register_lammps(_handle(lmp))
    if rc != 0:
        raise FiberLibraryError(f"fiber_register_lammps returned {rc}")
    return lmp


def lammps(*args, **kwargs):
    """Create a lammps.lammps(*args, **kwargs) and register the FIBER styles in it.

    A list or tuple as the only positional argument is passed as cmdargs, so
    ``lammps_fiber.lammps(["-log", "none"])`` works like
    ``lammps_fiber.lammps(cmdargs=["-log", "none"])``."""
    # load (and so check) libfiber before a LAMMPS instance is created
    load_library()
    try:
        import lammps as _lammps_mod
    except ImportError as exc:
        raise ImportError(
            "the LAMMPS Python module is not importable by this interpreter "
            f"({exc}). On Debian it is python3-lammps and only /usr/bin/python3 "
            "can import it.") from exc
    if len(args) == 1 and isinstance(args[0], (list, tuple)) and "cmdargs" not in kwargs:
        kwargs["cmdargs"] = list(args[0])
        args = ()
    lmp = _lammps_mod.lammps(*args, **kwargs)
    return register(lmp)


# name -> meaning; all but "p" are views of LAMMPS's arrays (library.h types)
FIBER_FIELDS = {
    "quat": "orientation quaternion (w, x, y, z), body e3 = segment axis, shape (nlocal, 4)",
    "p": "segment axis p = R(q) e3, shape (nlocal, 3) (computed from quat: a copy)",
    "halflen": "half-length l of the cylindrical part, shape (nlocal,)",
    "rest": "rest rotation q_prev^* q of the joint to the previous segment, (0, 0, 0, 0) if "
            "not set, shape (nlocal, 4)",
    "prev": "atom ID of the previous segment of the fiber (0: none), shape (nlocal,)",
    "next": "atom ID of the next segment of the fiber (0: none), shape (nlocal,)",
}


def extract_fiber(lmp, name):
    """The fiberseg per-atom field 'name' (see FIBER_FIELDS) of the atoms this
    rank owns, in LAMMPS's local order (match them with
    lmp.numpy.extract_atom("id")). Like lmp.numpy.extract_atom, the arrays are
    views of LAMMPS's memory, valid until LAMMPS reallocates it (a run,
    read_data, replicate ...): extract again after those, copy to keep.
    FiberLibraryError if the atom style is not fiberseg or the name unknown."""
    import numpy as np
    if name not in FIBER_FIELDS:
        raise FiberLibraryError(f"unknown fiberseg field {name!r}; known: {', '.join(FIBER_FIELDS)}")
    if name == "p":
        from .build import quat_axis
        q = extract_fiber(lmp, "quat")
        return quat_axis(q) if len(q) else np.zeros((0, 3))
    lib = load_library()
    if getattr(lib, "fiber_extract_atom", None) is None:
        raise FiberLibraryError(f"{_lib_path} has no fiber_extract_atom; rebuild FIBER")
    dtype, cols = ctypes.c_int(), ctypes.c_int()
    ptr = lib.fiber_extract_atom(_handle(lmp), name.encode(), ctypes.byref(dtype), ctypes.byref(cols))
    n = int(lmp.extract_global("nlocal"))
    if not ptr:
        if n == 0:
            return np.zeros((0, 4) if name in ("quat", "rest") else (0,))
        raise FiberLibraryError(f"no fiberseg field {name!r}: is the atom style fiberseg?")
    ctype = {0: ctypes.c_int32, 2: ctypes.c_double, 3: ctypes.c_double, 4: ctypes.c_int64}[dtype.value]
    size = n * max(cols.value, 1)
    arr = np.ctypeslib.as_array((ctype * size).from_address(ptr)) if size else np.zeros(0)
    return arr.reshape(n, cols.value) if cols.value else arr
