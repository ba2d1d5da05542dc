// Tests every case of the CGA oracle (cga_cases.json, computed by ganja.js and a bitmask
// implementation) against graspd's Multivector and, where a case is a typed operation, the
// typed entities too.
#include "tests/support/oracle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "server/cga/line.h"
#include "server/cga/motor.h"
#include "server/cga/multivector.h"
#include "server/cga/point.h"

namespace graspd::cga {
namespace {

// The oracle's stated tolerance: absolute, on every coefficient of order-1 inputs.
constexpr double kOracleTolerance = 1e-11;

Multivector FromJson(const nlohmann::json& terms) {
  Multivector m;
  for (const auto& [name, value] : terms.items())
    m[ParseBladeName(name)] += value.get<double>();
  return m;
}

double MaxDifference(const Multivector& a, const Multivector& b) {
  return (a - b).MaxAbs();
}

// What graspd computes for one case; the typed result too, where the case is a typed operation.
struct Computed {
  Multivector general;
  bool has_typed = false;
  Multivector typed;
};

Computed Compute(const nlohmann::json& c) {
  const std::string op = c.at("op");
  Computed out;
  auto a = [&] { return FromJson(c.at("a")); };
  auto b = [&] { return FromJson(c.at("b")); };
  if (op == "gp") {
    out.general = a() * b();
  } else if (op == "op") {
    out.general = a() ^ b();
  } else if (op == "lc") {
    out.general = LeftContraction(a(), b());
  } else if (op == "rc") {
    out.general = RightContraction(a(), b());
  } else if (op == "sp") {
    out.general = Multivector::Scalar(ScalarProduct(a(), b()));
  } else if (op == "reverse") {
    out.general = ~a();
  } else if (op == "involute") {
    out.general = a().GradeInvolution();
  } else if (op == "conjugate") {
    out.general = a().CliffordConjugate();
  } else if (op == "dual") {
    out.general = a().Dual();
  } else if (op == "undual") {
    out.general = a().Undual();
  } else if (op == "grade") {
    out.general = a().Grade(c.at("k").get<int>());
  } else if (op == "inverse") {
    out.general = a().Inverse();
    out.has_typed = true;  // the oracle's inverses are of versors: check the fast path too
    out.typed = a().VersorInverse();
  } else if (op == "sandwich") {
    out.general = a() * b() * ~a();
    // Where a is a motor and b a point, the typed closed form must agree.
    try {
      const Motor m = Motor::FromMultivector(a());
      const Point x = Point::FromMultivector(b());
      out.has_typed = true;
      out.typed = m(x).ToMultivector();
    } catch (const std::invalid_argument&) {
    }
  } else if (op == "point") {
    const auto& x = c.at("x");
    out.general = Point::FromEuclidean(x[0].get<double>(), x[1].get<double>(), x[2].get<double>())
                      .ToMultivector();
  } else if (op == "motor") {
    const Multivector line = FromJson(c.at("L"));
    const double theta = c.at("theta");
    out.general = Multivector::Scalar(std::cos(theta / 2)) - std::sin(theta / 2) * line;
    out.has_typed = true;
    out.typed = Motor::Rotation(Line::FromMultivector(line), theta).ToMultivector();
  } else {
    throw std::runtime_error("unknown oracle op '" + op + "'");
  }
  return out;
}

// Every case matches to the oracle tolerance; the worst case is named.
TEST(CgaOracle, EveryCaseMatches) {
  const auto path = graspd::testing::OracleDir() / "cga_cases.json";
  const nlohmann::json doc = graspd::testing::LoadJson(path);
  const auto& cases = doc.at("cases");
  ASSERT_FALSE(cases.empty()) << path;
  double worst = 0.0;
  std::string worst_case = "none";
  int typed_checked = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    const Multivector expected = FromJson(c.at("expected"));
    const Computed got = Compute(c);
    const double error = MaxDifference(got.general, expected);
    EXPECT_LE(error, kOracleTolerance) << "case " << i << " (" << c.at("op") << ")";
    if (error > worst) {
      worst = error;
      worst_case = std::to_string(i) + " (" + c.at("op").get<std::string>() + ")";
    }
    if (got.has_typed) {
      ++typed_checked;
      EXPECT_LE(MaxDifference(got.typed, expected), kOracleTolerance)
          << "typed path, case " << i << " (" << c.at("op") << ")";
    }
  }
  std::cout << "cga oracle: " << cases.size() << " cases, " << typed_checked
            << " also through typed entities; worst error " << worst << " at case " << worst_case
            << "\n";
  EXPECT_LE(worst, kOracleTolerance);
}

}  // namespace
}  // namespace graspd::cga
