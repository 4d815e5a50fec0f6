// SPDX-License-Identifier: GPL-2.0-only
// Spheroid resistance functions against MODEL.md 3.5 and their limits.
#include "fiber_resistance.h"

#include <cmath>
#include <string>
#include <gtest/gtest.h>

using namespace FiberNumerics;

namespace {
// MODEL.md 3.5, exact values as printed; each is checked to half a unit of its
// last printed digit (the table's own precision, <= 5e-6 for every entry)
struct Row {
  double re;
  const char *XA, *YA, *XC, *YC, *YH, *lambda;
};
const Row table[] = {
    {4.9, "0.36049", "0.47756", "2.9457e-2", "0.18775", "0.17274", "0.920032"},
    {10.5, "0.25985", "0.37593", "6.1629e-3", "0.13111", "0.12875", "0.982022"},
    {14.0, "0.23429", "0.34781", "3.4427e-3", "0.11774", "0.11655", "0.989848"},
    {21.0, "0.20548", "0.31460", "1.5212e-3", "0.10297", "0.10251", "0.995475"},
    {52.5, "0.16043", "0.25870", "2.4220e-4", "0.08025", "0.08019", "0.999275"},
};

// half a unit in the last printed digit of a decimal literal
double half_unit(const std::string &s)
{
  const size_t epos = s.find_first_of("eE");
  const std::string mant = s.substr(0, epos);
  const int exponent = epos == std::string::npos ? 0 : std::stoi(s.substr(epos + 1));
  const size_t dot = mant.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mant.size() - dot - 1);
  return 0.5 * std::pow(10.0, exponent - decimals) * (1.0 + 1e-9);
}

void expect_printed(double value, const char *printed, double re, const char *what)
{
  EXPECT_NEAR(value, std::stod(printed), half_unit(printed)) << what << " at r_e " << re;
}
}    // namespace

TEST(Resistance, MatchesModelTable)
{
  for (const Row &r : table) {
    const SpheroidResistance s = spheroid_resistance(r.re);
    expect_printed(s.XA, r.XA, r.re, "XA");
    expect_printed(s.YA, r.YA, r.re, "YA");
    expect_printed(s.XC, r.XC, r.re, "XC");
    expect_printed(s.YC, r.YC, r.re, "YC");
    expect_printed(s.YH, r.YH, r.re, "YH");
    expect_printed(s.lambda(), r.lambda, r.re, "lambda");
  }
}

TEST(Resistance, JefferyLambdaIdentity)
{
  // Y^H / Y^C = (r^2-1)/(r^2+1) in closed form (MODEL.md 3.3)
  for (double r : {1.0001, 1.01, 1.1, 2.0, 10.5, 52.5, 300.0, 1e4}) {
    const double lam = (r * r - 1.0) / (r * r + 1.0);
    EXPECT_NEAR(spheroid_resistance(r).lambda(), lam, 1e-13 * std::max(1.0, lam)) << r;
  }
}

TEST(Resistance, SphereLimit)
{
  // a sphere: translational and rotational functions 1, no strain torque
  const SpheroidResistance s = spheroid_resistance(1.0);
  EXPECT_DOUBLE_EQ(s.XA, 1.0);
  EXPECT_DOUBLE_EQ(s.YA, 1.0);
  EXPECT_DOUBLE_EQ(s.XC, 1.0);
  EXPECT_DOUBLE_EQ(s.YC, 1.0);
  EXPECT_DOUBLE_EQ(s.YH, 0.0);
  // continuity across the switch between series and closed form (e = 0.1):
  // the two sides are 1e-14 apart in r, |dX/dr| < 2 there
  const double r_switch = 1.0 / std::sqrt(1.0 - 0.01);
  const SpheroidResistance a = spheroid_resistance(r_switch * (1 - 5e-15));
  const SpheroidResistance b = spheroid_resistance(r_switch * (1 + 5e-15));
  for (double d : {a.XA - b.XA, a.YA - b.YA, a.XC - b.XC, a.YC - b.YC, a.YH - b.YH})
    EXPECT_LT(std::fabs(d), 1e-13);
}

TEST(Resistance, SlenderLimit)
{
  // MODEL.md 3.5 asymptotics; the relative error of the leading-order forms
  // is O(1/ln(2r)^2) for XA, YA, YC and O(ln r / r^2) for XC
  for (double r : {1e3, 1e4, 1e6}) {
    const SpheroidResistance s = spheroid_resistance(r);
    const double L = std::log(2.0 * r);
    const double tol = 2.0 / (L * L);
    EXPECT_NEAR(s.XA / ((2.0 / 3.0) / (L - 0.5)), 1.0, tol) << r;
    EXPECT_NEAR(s.YA / ((4.0 / 3.0) / (L + 0.5)), 1.0, tol) << r;
    EXPECT_NEAR(s.YC / ((1.0 / 3.0) / (L - 0.5)), 1.0, tol) << r;
    EXPECT_NEAR(s.XC / (2.0 / (3.0 * r * r)), 1.0, 5.0 * L / (r * r) + 1e-9) << r;
  }
}

TEST(Resistance, RejectsOblate)
{
  EXPECT_THROW(spheroid_resistance(0.5), std::domain_error);
  EXPECT_THROW(spheroid_resistance(std::nan("")), std::domain_error);
}

TEST(Mobility, InverseOfResistanceTensors)
{
  const double a = 1.3, re = 10.5, eta = 2.0, pi = 3.14159265358979323846;
  const SpheroidResistance s = spheroid_resistance(re);
  const SegmentMobility m = segment_mobility(a, re, eta);
  EXPECT_DOUBLE_EQ(m.mu_t_par * 6 * pi * eta * a * s.XA, 1.0);
  EXPECT_DOUBLE_EQ(m.mu_t_perp * 6 * pi * eta * a * s.YA, 1.0);
  EXPECT_DOUBLE_EQ(m.mu_r_par * 8 * pi * eta * a * a * a * s.XC, 1.0);
  EXPECT_DOUBLE_EQ(m.mu_r_perp * 8 * pi * eta * a * a * a * s.YC, 1.0);
}
