// FCL 0.7 as a peer: static and moving objects in two DynamicAABBTree
// managers (one manager holding both spends its time on static-static pairs),
// the moving manager collided with itself and with the static one, FCL's
// narrow phase (libccd GJK) on each broad-phase candidate that is incompatible.
#include <algorithm>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include "peer.h"

namespace octoguard::bench {

namespace {

class FclPeer final : public Peer {
 public:
  explicit FclPeer(const PeerScene& ps) : ps_(ps), kin_(*ps.scene) {
    objects_.reserve(ps.prims.size());
    std::vector<fcl::CollisionObjectd*> statics, movers;
    for (const PeerPrim& p : ps.prims) {
      std::shared_ptr<fcl::CollisionGeometryd> g;
      switch (p.kind) {
        case CoreKind::kPoint: g = std::make_shared<fcl::Sphered>(p.radius); break;
        case CoreKind::kSegment: g = std::make_shared<fcl::Capsuled>(p.radius, p.length); break;
        case CoreKind::kBox: g = std::make_shared<fcl::Boxd>(2 * p.half); break;
      }
      auto o = std::make_unique<fcl::CollisionObjectd>(g, p.robot >= 0 ? fcl::Transform3d::Identity() : p.X_LP);
      o->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(p.id)));
      o->computeAABB();
      (p.robot >= 0 ? movers : statics).push_back(o.get());
      objects_.push_back(std::move(o));
    }
    static_mgr_.registerObjects(statics);
    static_mgr_.setup();
    moving_mgr_.registerObjects(movers);
    moving_mgr_.setup();
    pairs_.reserve(ps.moving.size() * ps.prims.size());
  }

  const char* Name() const override { return "FCL 0.7 (DynamicAABBTree x2)"; }

  void Step(std::span<const double> q) override {
    kin_.Update(q);
    for (int id : ps_.moving) {
      const PeerPrim& p = ps_.prims[id];
      fcl::CollisionObjectd& o = *objects_[id];
      o.setTransform(kin_.X_WL(p.robot, p.link) * p.X_LP);
      o.computeAABB();
    }
    moving_mgr_.update();
    pairs_.clear();
    moving_mgr_.collide(this, &FclPeer::Callback);
    moving_mgr_.collide(&static_mgr_, this, &FclPeer::Callback);
    std::sort(pairs_.begin(), pairs_.end());
  }

  std::span<const std::pair<int, int>> Pairs() const override { return pairs_; }

 private:
  static bool Callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
    auto* self = static_cast<FclPeer*>(data);
    const int a = static_cast<int>(reinterpret_cast<std::intptr_t>(o1->getUserData()));
    const int b = static_cast<int>(reinterpret_cast<std::intptr_t>(o2->getUserData()));
    if (a == b || self->ps_.Compatible(a, b)) return false;
    self->result_.clear();
    fcl::collide(o1, o2, self->request_, self->result_);
    if (self->result_.isCollision()) self->pairs_.emplace_back(std::min(a, b), std::max(a, b));
    return false;  // never stop early: every pair is wanted
  }

  const PeerScene& ps_;
  PeerKinematics kin_;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects_;
  fcl::DynamicAABBTreeCollisionManagerd static_mgr_, moving_mgr_;
  fcl::CollisionRequestd request_;
  fcl::CollisionResultd result_;
  std::vector<std::pair<int, int>> pairs_;
};

}  // namespace

std::unique_ptr<Peer> MakeFclPeer(const PeerScene& ps) { return std::make_unique<FclPeer>(ps); }

}  // namespace octoguard::bench
