// Uses the kernel (a distance, a monitor) and the file formats (a scene
// parsed from text) through the installed package.
#include <cstdio>

#include <octoguard/core/geometry.h>
#include <octoguard/core/monitor.h>
#include <octoguard/io/scene_file.h>

int main() {
  using octoguard::Primitive;
  using octoguard::Vec3;
  auto a = Primitive::Sphere(Vec3(0, 0, 0), 0.5);
  auto b = Primitive::Sphere(Vec3(2, 0, 0), 0.5);
  if (!a || !b) return 2;
  const double d = octoguard::Distance(a.value(), b.value());
  std::printf("consumer: distance %g m\n", d);

  const char* text = R"({"format": "octoguard-scene/1",
    "workspace": {"origin_m": [-1, -1, -1], "edge_m": 2},
    "timing": {"cycle_s": 0.01},
    "objects": [{"name": "ball", "shape": {"type": "sphere", "center_m": [0, 0, 0], "radius_m": 0.1}}]})";
  auto scene = octoguard::ParseScene(text, "consumer.json");
  if (!scene) {
    std::printf("consumer: %s\n", scene.error().message.c_str());
    return 3;
  }
  auto monitor = octoguard::Monitor::Create(scene.value());
  if (!monitor) {
    std::printf("consumer: %s\n", monitor.error().message.c_str());
    return 4;
  }
  std::printf("consumer: scene with %zu object(s), monitor ready\n", scene.value().objects.size());
  return d == 1.0 ? 0 : 1;
}
