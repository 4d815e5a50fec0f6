// SPDX-License-Identifier: GPL-2.0-only
// One contact of the force evaluation that takes part in the velocity solve
// (static friction, MODEL.md 2.7, or an implicit normal force, 7.2), as pair
// fiber/friction records it: plain data, sent between ranks as bytes.
#ifndef FIBER_CONTACT_RECORD_H
#define FIBER_CONTACT_RECORD_H

#include <cstdint>

namespace FiberNumerics {

struct ContactRecord {
  std::int64_t tag_a, tag_b;      // the segments (a owns the record)
  std::int64_t fiber_a, fiber_b;  // their fibers (molecule IDs)
  double ra[3], rb[3];            // contact point (gap midpoint) minus each centre (b: its image's)
  double n[3];                    // unit normal from a to b
  double fn;                      // normal force magnitude F e^(-a h)
  double mu_s, mu_k;              // 0 when the contact has no friction row
  double dx[3];                   // centre of b's image minus centre of a
  double compliance;              // 1/(a dt F_N) of the implicit normal row; 0: explicit
  double decay;                   // a of the normal force law F e^(-a h)
};

}    // namespace FiberNumerics

#endif
