// The peers of the benchmark (FCL, Bullet): the same scene, primitives,
// buffer and compatibility as octoguard's monitor, driven by the same joint
// samples. Each peer runs the robots' forward kinematics itself (Forward, the
// same routine the monitor uses), poses its objects, and reports every
// incompatible pair whose extended shapes touch, sorted. Benchmark code only:
// never linked into the library.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "octoguard/core/monitor.h"
#include "octoguard/core/scene.h"

namespace octoguard::bench {

/// One primitive as a peer sees it, with the monitor's id.
struct PeerPrim {
  int id = -1;
  int robot = -1, link = -1;   ///< the link that moves it (robot < 0: static)
  CoreKind kind = CoreKind::kPoint;
  double radius = 0, length = 0;  ///< sphere/capsule radius (extended), capsule core length
  Vec3 half = Vec3::Zero();       ///< box half extents
  Pose X_LP = Pose::Identity();   ///< the shape's own frame (centre; capsule axis along z) in its link (or W)
};

struct PeerScene {
  const Scene* scene = nullptr;
  std::vector<PeerPrim> prims;                 ///< statics and movers, in monitor id order
  std::vector<int> moving;                     ///< ids of the moving ones
  std::vector<std::vector<std::uint8_t>> compatible_row;  ///< per moving: row over all ids (1 = never warns)
  std::vector<int> moving_row;                 ///< id -> row in compatible_row, or -1
  std::string unsupported;                     ///< non-empty: a shape the peers cannot represent

  [[nodiscard]] bool Compatible(int a, int b) const {
    const int ra = moving_row[a];
    if (ra >= 0) return compatible_row[ra][b] != 0;
    const int rb = moving_row[b];
    return rb >= 0 ? compatible_row[rb][a] != 0 : true;  // static-static never warns
  }
};

/// Builds the peers' view from the scene and the monitor made from it; the
/// moving primitives are extended by the monitor's buffer (a capsule or sphere
/// of radius r + b is exactly the extended shape).
PeerScene MakePeerScene(const Scene& scene, const Monitor& monitor);

class Peer {
 public:
  virtual ~Peer() = default;
  [[nodiscard]] virtual const char* Name() const = 0;
  /// One cycle: kinematics, pose update, broad and narrow phase.
  virtual void Step(std::span<const double> q) = 0;
  /// The pairs (a < b) of the last Step, sorted.
  [[nodiscard]] virtual std::span<const std::pair<int, int>> Pairs() const = 0;
  /// Heap allocations the peer made outside operator new (Bullet's allocator).
  [[nodiscard]] virtual long ForeignAllocations() const { return 0; }
};

/// The link poses every peer computes; no allocation after construction.
class PeerKinematics {
 public:
  explicit PeerKinematics(const Scene& scene);
  void Update(std::span<const double> q);
  [[nodiscard]] const Pose& X_WL(int robot, int link) const { return x_[robot][link]; }

 private:
  const Scene* scene_;
  std::vector<std::vector<Pose>> x_;
  std::vector<int> offset_;
};

/// nullptr when the peer was not built (the package is missing).
std::unique_ptr<Peer> MakeFclPeer(const PeerScene& ps);
std::unique_ptr<Peer> MakeBulletPeer(const PeerScene& ps);

}  // namespace octoguard::bench
