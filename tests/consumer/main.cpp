#include <cstdio>

#include <octoguard/geometry.h>

int main() {
  using octoguard::Primitive;
  using octoguard::Vec3;
  auto a = Primitive::Sphere(Vec3(0, 0, 0), 0.5);
  auto b = Primitive::Sphere(Vec3(2, 0, 0), 0.5);
  if (!a || !b) return 2;
  const double d = octoguard::Distance(a.value(), b.value());
  std::printf("consumer: distance %g m\n", d);
  return d == 1.0 ? 0 : 1;
}
