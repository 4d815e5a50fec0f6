/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "fiber_data_check.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace FiberData {
namespace {

const char *ATOMS_COLUMNS = "12 values (id fiber-ID type radius half-length qw qx qy qz x y z) "
                            "or 15 (the same and the image flags ix iy iz)";
const char *VELOCITY_COLUMNS = "11 values (id vx vy vz wx wy wz and the rest rotation r0 r1 r2 r3)";
const char *BOND_COLUMNS = "4 integers (bond-ID bond-type atom-1 atom-2)";

std::vector<std::string> words_of(const std::string &line)
{
  std::istringstream in(line.substr(0, line.find('#')));
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

bool to_double(const std::string &s, double &v)
{
  errno = 0;
  char *end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && errno != ERANGE && std::isfinite(v);
}

bool to_long(const std::string &s, long long &v)
{
  errno = 0;
  char *end = nullptr;
  v = std::strtoll(s.c_str(), &end, 10);
  return end != s.c_str() && *end == '\0' && errno != ERANGE;
}

bool ends_with(const std::vector<std::string> &w, const std::vector<std::string> &tail)
{
  if (w.size() <= tail.size()) return false;
  for (size_t k = 0; k < tail.size(); k++)
    if (w[w.size() - tail.size() + k] != tail[k]) return false;
  return true;
}

struct Failure {
  std::string what;
};

// the file, a line at a time, with the line numbers of the messages
class Reader {
 public:
  Reader(std::istream &in, const std::string &name) : in(in), name(name) {}
  bool next(std::string &line)
  {
    if (!std::getline(in, line)) return false;
    number++;
    return true;
  }
  [[noreturn]] void fail(const std::string &what) const
  {
    throw Failure{"Data file " + name + ", line " + std::to_string(number) + ": " + what};
  }
  [[noreturn]] void fail_eof(const std::string &what) const
  {
    throw Failure{"Data file " + name + " ends after line " + std::to_string(number) + ": " + what};
  }
  int number = 0;

 private:
  std::istream &in;
  const std::string &name;
};

struct Header {
  long long atoms = 0, bonds = 0, atom_types = 0, bond_types = 0;
  double lo[3] = {-0.5, -0.5, -0.5}, hi[3] = {0.5, 0.5, 0.5}, tilt[3] = {0.0, 0.0, 0.0};    // xy xz yz
};

// header keywords of this LAMMPS version: a line ending in one of them is a
// header line, the first other non-blank line is a section keyword
const std::vector<std::vector<std::string>> HEADER_KEYS = {
    {"atoms"},          {"bonds"},         {"angles"},          {"dihedrals"},      {"impropers"},
    {"atom", "types"},  {"bond", "types"}, {"angle", "types"},  {"dihedral", "types"},
    {"improper", "types"}, {"extra", "bond", "per", "atom"}, {"extra", "angle", "per", "atom"},
    {"extra", "dihedral", "per", "atom"}, {"extra", "improper", "per", "atom"},
    {"extra", "special", "per", "atom"}, {"ellipsoids"}, {"lines"}, {"triangles"}, {"bodies"},
    {"xlo", "xhi"},     {"ylo", "yhi"},    {"zlo", "zhi"},      {"xy", "xz", "yz"}};

long long count_of(const Reader &r, const std::vector<std::string> &w, const char *what)
{
  long long n;
  if (!to_long(w[0], n) || n < 0)
    r.fail("'" + w[0] + "' is not a count of " + what + "; the header needs an integer >= 0");
  return n;
}

// reads the header; returns the words of the first section keyword (empty: none)
std::vector<std::string> read_header(Reader &r, Header &h)
{
  std::string line;
  if (!r.next(line)) r.fail_eof("the file is empty");    // the title line
  while (r.next(line)) {
    auto w = words_of(line);
    if (w.empty()) continue;
    const std::vector<std::string> *key = nullptr;
    for (const auto &k : HEADER_KEYS)
      if (ends_with(w, k)) key = &k;
    if (!key) return w;
    const std::string &k0 = (*key)[0];
    if (k0 == "atoms") h.atoms = count_of(r, w, "atoms");
    else if (k0 == "bonds") h.bonds = count_of(r, w, "bonds");
    else if (key->size() == 2 && (*key)[1] == "types") {
      const long long n = count_of(r, w, "types");
      if (k0 == "atom") h.atom_types = n;
      if (k0 == "bond") h.bond_types = n;
    } else if (k0 == "xlo" || k0 == "ylo" || k0 == "zlo") {
      const int d = k0[0] - 'x';
      if (w.size() != 4 || !to_double(w[0], h.lo[d]) || !to_double(w[1], h.hi[d]) || !(h.lo[d] < h.hi[d]))
        r.fail("box bounds '" + line + "' are not allowed; need two finite numbers lo < hi and '" + k0 +
               " " + (*key)[1] + "'");
    } else if (k0 == "xy") {
      if (w.size() != 6 || !to_double(w[0], h.tilt[0]) || !to_double(w[1], h.tilt[1]) ||
          !to_double(w[2], h.tilt[2]))
        r.fail("tilt factors '" + line + "' are not allowed; need three finite numbers and 'xy xz yz'");
    }
  }
  return {};
}

// fractional coordinates of x in the (triclinic) box: inside is [0, 1)
void fractional(const Header &h, const double x[3], double u[3])
{
  const double L[3] = {h.hi[0] - h.lo[0], h.hi[1] - h.lo[1], h.hi[2] - h.lo[2]};
  u[2] = (x[2] - h.lo[2]) / L[2];
  u[1] = (x[1] - h.lo[1] - h.tilt[2] * u[2]) / L[1];
  u[0] = (x[0] - h.lo[0] - h.tilt[0] * u[1] - h.tilt[1] * u[2]) / L[0];
}

class Checker {
 public:
  Checker(Reader &r, const Header &h) : r(r), h(h) {}

  // the blank line LAMMPS skips after a section keyword
  void skip_blank(const std::string &section)
  {
    std::string line;
    if (!r.next(line)) r.fail_eof("the " + section + " section has no lines");
    if (!words_of(line).empty())
      r.fail("the line after the section keyword '" + section + "' must be blank (LAMMPS skips it)");
  }

  std::vector<std::string> section_line(const std::string &section, long long k, long long n)
  {
    std::string line;
    if (!r.next(line))
      r.fail_eof("the " + section + " section has " + std::to_string(k) + " lines, the header declares " +
                 std::to_string(n));
    return words_of(line);
  }

  void atoms()
  {
    skip_blank("Atoms");
    seen_atoms = true;
    for (long long k = 0; k < h.atoms; k++) {
      const auto w = section_line("Atoms", k, h.atoms);
      if (w.size() != 12 && w.size() != 15)
        r.fail("the Atoms line has " + std::to_string(w.size()) + " values; atom_style fiberseg needs " +
               ATOMS_COLUMNS + (w.empty() || !std::isdigit(static_cast<unsigned char>(w[0][0]))
                                    ? " (is the section shorter than the header's " + std::to_string(h.atoms) + " atoms?)"
                                    : ""));
      long long id, mol, type;
      if (!to_long(w[0], id) || id < 1 || id > INT_MAX)
        r.fail("atom ID '" + w[0] + "' is not allowed; it must be an integer >= 1");
      if (!to_long(w[1], mol) || mol < 0)
        r.fail("fiber ID '" + w[1] + "' of atom " + w[0] + " is not allowed; it must be an integer >= 0");
      if (!to_long(w[2], type) || type < 1 || type > h.atom_types)
        r.fail("atom type '" + w[2] + "' of atom " + w[0] + " is not allowed; the header declares " +
               std::to_string(h.atom_types) + " atom types (1.." + std::to_string(h.atom_types) + ")");
      static const char *names[] = {"radius", "half-length", "qw", "qx", "qy", "qz", "x", "y", "z"};
      double v[9];
      for (int c = 0; c < 9; c++)
        if (!to_double(w[3 + c], v[c]))
          r.fail(std::string(names[c]) + " '" + w[3 + c] + "' of atom " + w[0] + " is not a finite number");
      double u[3];
      fractional(h, v + 6, u);
      for (int d = 0; d < 3; d++)
        if (std::fabs(u[d] - 0.5) > MAX_BOX_LENGTHS)
          r.fail(std::string("position ") + names[6 + d] + " = " + w[9 + d] + " of atom " + w[0] +
                 " is more than " + std::to_string(static_cast<int>(MAX_BOX_LENGTHS)) +
                 " box lengths from the box; positions must lie near the box (image flags give the periodic image)");
      for (size_t c = 12; c < w.size(); c++) {
        long long img;
        if (!to_long(w[c], img) || std::llabs(img) > 512)
          r.fail("image flag '" + w[c] + "' of atom " + w[0] + " is not allowed; image flags are integers in [-512, 512]");
      }
      const auto seen = line_of.emplace(id, r.number);
      if (!seen.second)
        r.fail("atom ID " + w[0] + " appears a second time (first on line " +
               std::to_string(seen.first->second) + "); atom IDs must be unique");
    }
  }

  void velocities()
  {
    skip_blank("Velocities");
    for (long long k = 0; k < h.atoms; k++) {
      const auto w = section_line("Velocities", k, h.atoms);
      if (w.size() != 11)
        r.fail("the Velocities line has " + std::to_string(w.size()) + " values; atom_style fiberseg needs " +
               VELOCITY_COLUMNS);
      long long id;
      if (!to_long(w[0], id) || (seen_atoms && !line_of.count(id)))
        r.fail("atom ID '" + w[0] + "' of the Velocities section is not an atom of the Atoms section");
      for (int c = 1; c < 11; c++) {
        double v;
        if (!to_double(w[c], v)) r.fail("value '" + w[c] + "' of atom " + w[0] + " is not a finite number");
      }
    }
  }

  void bonds()
  {
    skip_blank("Bonds");
    if (!seen_atoms) r.fail("the Bonds section must come after the Atoms section");
    for (long long k = 0; k < h.bonds; k++) {
      const auto w = section_line("Bonds", k, h.bonds);
      long long v[4];
      if (w.size() != 4)
        r.fail("the Bonds line has " + std::to_string(w.size()) + " values; it needs " + BOND_COLUMNS +
               " (the header declares " + std::to_string(h.bonds) + " bonds)");
      for (int c = 0; c < 4; c++)
        if (!to_long(w[c], v[c])) r.fail("'" + w[c] + "' of the Bonds line is not an integer; it needs " + BOND_COLUMNS);
      if (v[1] < 1 || v[1] > h.bond_types)
        r.fail("bond type " + w[1] + " is not allowed; the header declares " + std::to_string(h.bond_types) +
               " bond types");
      for (int c = 2; c < 4; c++)
        if (!line_of.count(v[c])) r.fail("bond " + w[0] + " joins atom " + w[c] + ", which is not in the Atoms section");
      if (v[2] == v[3]) r.fail("bond " + w[0] + " joins atom " + w[2] + " to itself");
    }
  }

  // a section of n lines that is not checked
  void skip(const std::string &section, long long n)
  {
    skip_blank(section);
    for (long long k = 0; k < n; k++) section_line(section, k, n);
  }

 private:
  Reader &r;
  const Header &h;
  bool seen_atoms = false;
  std::unordered_map<long long, int> line_of;    // atom ID -> line
};

}    // namespace

std::string check_fiberseg_data(std::istream &in, const std::string &name)
{
  Reader r(in, name);
  Header h;
  try {
    auto w = read_header(r, h);
    Checker check(r, h);
    while (!w.empty()) {
      std::string key = w[0];
      for (size_t k = 1; k < w.size(); k++) key += " " + w[k];
      if (key == "Atoms") check.atoms();
      else if (key == "Velocities") check.velocities();
      else if (key == "Bonds") check.bonds();
      else if (key == "Masses" || key == "Pair Coeffs") check.skip(key, h.atom_types);
      else if (key == "PairIJ Coeffs") check.skip(key, h.atom_types * (h.atom_types + 1) / 2);
      else if (key == "Bond Coeffs") check.skip(key, h.bond_types);
      else return "";    // not a section of fiberseg files: the stock reader decides
      w.clear();
      std::string line;
      while (w.empty() && r.next(line)) w = words_of(line);
    }
  } catch (const Failure &f) {
    return f.what;
  }
  return "";
}

}    // namespace FiberData
