// graspd_cga_tour: a short tour of graspd's conformal geometric algebra, printing each result
// next to what it means geometrically. Every number printed is computed, not quoted.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "server/cga/circle.h"
#include "server/cga/line.h"
#include "server/cga/motor.h"
#include "server/cga/plane.h"
#include "server/cga/point.h"
#include "server/cga/sphere.h"

namespace {

using namespace graspd::cga;

void Print(const char* what, const Eigen::Vector3d& v, const char* meaning) {
  std::printf("  %-34s (%+.4f, %+.4f, %+.4f)  %s\n", what, v.x(), v.y(), v.z(), meaning);
}

void Print(const char* what, double v, const char* meaning) {
  std::printf("  %-34s %+.6f  %s\n", what, v, meaning);
}

}  // namespace

int main() {
  std::printf("graspd CGA tour: G(4,1), e_inf = e4 + e5, e_o = (e5 - e4)/2, I_c = e12345\n\n");

  std::printf("Points (eq. 5) and distances\n");
  const Point a = Point::FromEuclidean(0.10, 0.00, 0.05);
  const Point b = Point::FromEuclidean(0.00, 0.10, 0.05);
  const Point c = Point::FromEuclidean(-0.10, 0.00, 0.05);
  std::printf("  X = %s\n", a.ToMultivector().ToString().c_str());
  Print("-2 X.Y for a=(0.1,0,0.05), b", -2.0 * Inner(a, b), "= |a-b|^2 = 0.02 m^2");

  std::printf("\nThe circle through three fingertips (eq. 10) and its plane\n");
  const Circle z = Circle::Through(a, b, c);
  Print("centre of a^b^c", z.Center(), "the circle's centre (m)");
  Print("radius", z.Radius(), "m (the three points lie 0.1 m from it)");
  Print("normal of the carrier plane", z.Normal(), "right-handed about a->b->c");

  std::printf("\nA sphere from four points (eq. 7)\n");
  const Sphere s = Sphere::Through(a, b, c, Point::FromEuclidean(0.0, 0.0, 0.15));
  Print("centre", s.Center(), "m");
  Print("radius", s.Radius(), "m");

  std::printf("\nMotors (eq. 19): rotation about a joint axis line, then a translation\n");
  const Line axis = Line::Through({0.025, 0.0, 0.084}, {0.0, 0.0, 1.0});
  const Motor turn = Motor::Rotation(axis, std::numbers::pi / 2);
  const Point tip = Point::FromEuclidean(0.025, 0.05, 0.084);
  Print("(0.025,0.05,0.084) turned +90 deg", turn(tip).Euclidean(),
        "about the vertical line through (0.025,0,0.084)");
  const Motor lift = Motor::Translation({0.0, 0.0, 0.1});
  Print("then lifted 0.1 m", (lift * turn)(tip).Euclidean(), "(lift * turn)(x) = lift(turn(x))");
  const Line log = (lift * turn).Log();
  Print("Log of that motor: direction", log.Direction(), "pi/4 about -z: half the angle");
  std::printf("  %-34s %.1e  (round-off only)\n", "Exp(Log(M)) - M, largest coefficient",
              (Motor::Exp(log).ToMultivector() - (lift * turn).ToMultivector()).MaxAbs());

  std::printf("\nA plane (eqs. 8-9) and reflection in it (eq. 13, sign fixed)\n");
  const Plane table = Plane::Through(a, b, c);
  Print("normal", table.Normal(), "");
  Print("Hesse distance", table.Distance(), "m");
  Print("(0,0,0.15) mirrored in it", Reflect(table, Point::FromEuclidean(0, 0, 0.15)).Euclidean(),
        "lands 0.1 m below the plane");
  return 0;
}
