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
  3. <repository>/build/libfiber.so, relative to this package's file.
A variable that is set but points at nothing is an error, not a reason to try
the next place.

Sub-modules: ``lammps_fiber.build`` (data-file builders, also a command-line
tool), ``lammps_fiber.analysis`` (theory and post-processing; numpy only).
"""

import ctypes
import os

__all__ = ["lammps", "register", "library_path", "load_library", "FiberLibraryError"]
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


def library_path():
    """Absolute path of libfiber.so: FIBER_LIBRARY, else $FIBER_BUILD_DIR/libfiber.so,
    else <repo>/build/libfiber.so. An environment variable that is set must be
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
