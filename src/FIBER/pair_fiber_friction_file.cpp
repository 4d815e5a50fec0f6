/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "pair_fiber_friction_file.h"

#include "comm.h"
#include "error.h"
#include "fmt/format.h"
#include "lammps.h"
#include "potential_file_reader.h"
#include "tokenizer.h"
#include "utils.h"

#include <cmath>
#include <cstdlib>
#include <dlfcn.h>
#include <mpi.h>

using namespace LAMMPS_NS;

namespace {
// pair fiber/friction cuts every type pair at a h_c = 20 (DEFAULT_AHC of
// pair_fiber_friction.cpp); a file's h_c must be that cutoff
constexpr double STYLE_AHC = 20.0;
constexpr int NVALUES = 7;    // set law F a h_c mu_s mu_k
const char *USAGE = "; usage: pair_coeff I J file <file> <set> [mu_s <value>] [mu_k <value>]";

bool exists(const std::string &path)
{
  return !path.empty() && utils::file_is_readable(path);
}

// <libdir>/../share/fiber/potentials of the libfiber.so this code is in
std::string installed_dir()
{
  Dl_info info;
  if (!dladdr(reinterpret_cast<void *>(&installed_dir), &info) || !info.dli_fname) return "";
  char *lib = realpath(info.dli_fname, nullptr);    // prefix/lib/libfiber.so, links resolved
  if (!lib) return "";
  const std::string prefix = utils::path_dirname(utils::path_dirname(lib));
  free(lib);
  return prefix + "/share/fiber/potentials";
}

struct Entry {
  std::string set, law;
  double v[5];    // F a h_c mu_s mu_k
};

// rank 0: the entry of 'set' in 'file' (ERROR via error->one otherwise)
Entry read_entry(LAMMPS *lmp, const std::string &file, const std::string &set)
{
  Error *error = lmp->error;
  PotentialFileReader reader(lmp, file, "pair fiber/friction");
  std::vector<std::string> names;
  Entry found;
  char *line;
  while ((line = reader.next_line(NVALUES))) {
    ValueTokenizer values(line);
    Entry e;
    e.set = values.next_string();
    const int n = static_cast<int>(values.count());
    if (n != NVALUES)
      error->one(FLERR, "Pair fiber/friction potential file {}: set {} has {} values; an entry needs {}: "
                        "set law F a h_c mu_s mu_k", file, e.set, n, NVALUES);
    e.law = values.next_string();
    try {
      for (double &v : e.v) v = values.next_double();
    } catch (TokenizerException &exc) {
      error->one(FLERR, "Pair fiber/friction potential file {}: set {}: {}; F a h_c mu_s mu_k must be numbers",
                 file, e.set, exc.what());
    }
    for (const auto &known : names)
      if (known == e.set) error->one(FLERR, "Pair fiber/friction potential file {}: set {} appears twice", file, e.set);
    names.push_back(e.set);
    if (e.set == set) found = e;
  }
  if (names.empty())    // a directory reads as an empty file
    error->one(FLERR, "Pair fiber/friction potential file {} holds no sets (is it an empty file or a directory?); "
                      "each line is: set law F a h_c mu_s mu_k", file);
  if (found.set.empty())
    error->one(FLERR, "Pair fiber/friction potential file {} has no set {}; its sets: {}", file, set,
               fmt::format("{}", fmt::join(names, ", ")));
  const Entry &e = found;
  const std::string where = fmt::format("Pair fiber/friction potential file {}, set {}: ", file, set);
  if (e.law != "scaled" && e.law != "constant")
    error->one(FLERR, where + "law {} is unknown; it must be scaled or constant", e.law);
  const double F = e.v[0], a = e.v[1], hc = e.v[2], ms = e.v[3], mk = e.v[4];
  if (!(F >= 0.0) || !std::isfinite(F)) error->one(FLERR, where + "F = {} is not allowed; it must be >= 0", F);
  if (!(a > 0.0) || !std::isfinite(a)) error->one(FLERR, where + "a = {} is not allowed; it must be > 0", a);
  if (!(ms >= 0.0) || !(mk >= 0.0) || !(mk <= ms) || !std::isfinite(ms))
    error->one(FLERR, where + "mu_s = {}, mu_k = {} are not allowed; need 0 <= mu_k <= mu_s", ms, mk);
  if (!(std::fabs(a * hc - STYLE_AHC) <= 1e-9 * STYLE_AHC))
    error->one(FLERR, where + "h_c = {} is not the gap cutoff of pair fiber/friction, a h_c = 20 (h_c = {}); "
                              "give h_c = 20/a, and 'pair_style fiber/friction cutoff' for another cutoff",
               hc, STYLE_AHC / a);
  return e;
}
}    // namespace

// the potentials of the FIBER source tree (CMake build); in a LAMMPS tree
// (src/FIBER/Install.sh) files are found by path or LAMMPS_POTENTIALS
#ifndef FIBER_SOURCE_POTENTIALS
#define FIBER_SOURCE_POTENTIALS ""
#endif

std::string LAMMPS_NS::fiber_potential_path(const std::string &file)
{
  if (exists(file) || utils::strmatch(file, "^/")) return file;
  const char *env = std::getenv("LAMMPS_POTENTIALS");
  if (env && exists(std::string(env) + "/" + utils::path_basename(file))) return file;
  // an installed libfiber prefers its own share directory
  for (const std::string &dir : {installed_dir(), std::string(FIBER_SOURCE_POTENTIALS)})
    if (!dir.empty() && exists(dir + "/" + file)) return dir + "/" + file;
  return file;    // the reader reports where it looked
}

std::vector<std::string> LAMMPS_NS::fiber_friction_file_args(LAMMPS *lmp, int narg, char **arg)
{
  if (narg < 5 || narg % 2 == 0)
    lmp->error->all(FLERR, fmt::format("Incorrect args for pair coefficients of fiber/friction: 'file' takes a "
                                       "file, a set name and keyword/value pairs{}", USAGE));
  const std::string file = fiber_potential_path(arg[3]), set = arg[4];
  Entry e;
  if (lmp->comm->me == 0) e = read_entry(lmp, file, set);
  MPI_Bcast(e.v, 5, MPI_DOUBLE, 0, lmp->world);
  // a sweep of the friction coefficients keeps the contact law of the set
  for (int iarg = 5; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg];
    if (key != "mu_s" && key != "mu_k")
      lmp->error->all(FLERR, fmt::format("Pair fiber/friction pair_coeff keyword {} is unknown{}", key, USAGE));
    e.v[key == "mu_s" ? 3 : 4] = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
  }
  int scaled = e.law == "scaled";
  MPI_Bcast(&scaled, 1, MPI_INT, 0, lmp->world);
  std::vector<std::string> out = {arg[0], arg[1]};
  if (scaled) out.emplace_back("scaled");
  out.push_back(fmt::format("{:.17g}", e.v[0]));
  out.push_back(fmt::format("{:.17g}", e.v[1]));
  out.push_back(fmt::format("{:.17g}", e.v[3]));
  out.push_back(fmt::format("{:.17g}", e.v[4]));
  return out;
}
