// Bullet 3 (double precision build) as a peer: btCollisionWorld with
// btDbvtBroadphase; statics flagged static and asleep (their bounds are not
// recomputed, and static-static pairs are never dispatched); margins: boxes
// set to zero, spheres and capsules carry their radius as the margin, so every
// shape is exact. An overlap filter drops compatible pairs before the narrow
// phase. Each cycle's manifolds are read (points at distance <= 0) and then
// cleared, so no stale point from an earlier cycle can be reported.
#include <algorithm>
#include <atomic>
#include <cstdlib>

#include <btBulletCollisionCommon.h>

#include "peer.h"

namespace octoguard::bench {

namespace {

std::atomic<long> g_bullet_allocs{0};
void* CountingAlloc(size_t n) {
  ++g_bullet_allocs;
  return std::malloc(n);
}
void CountingFree(void* p) { std::free(p); }

btTransform ToBt(const Pose& X) {
  const auto& m = X.linear();
  btTransform t;
  t.setBasis(btMatrix3x3(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)));
  t.setOrigin(btVector3(X.translation().x(), X.translation().y(), X.translation().z()));
  return t;
}

class BulletPeer final : public Peer {
 public:
  explicit BulletPeer(const PeerScene& ps)
      : ps_(ps), kin_(*ps.scene), dispatcher_(&config_), world_(&dispatcher_, &broadphase_, &config_) {
    world_.setForceUpdateAllAabbs(false);
    world_.getPairCache()->setOverlapFilterCallback(&filter_);
    filter_.ps = &ps;
    objects_.resize(ps.prims.size());
    for (const PeerPrim& p : ps.prims) {
      std::unique_ptr<btCollisionShape> s;
      switch (p.kind) {
        case CoreKind::kPoint: s = std::make_unique<btSphereShape>(p.radius); break;
        case CoreKind::kSegment: s = std::make_unique<btCapsuleShapeZ>(p.radius, p.length); break;
        case CoreKind::kBox:
          s = std::make_unique<btBoxShape>(btVector3(p.half.x(), p.half.y(), p.half.z()));
          s->setMargin(0);
          break;
      }
      auto o = std::make_unique<btCollisionObject>();
      o->setCollisionShape(s.get());
      o->setUserIndex(p.id);
      o->setWorldTransform(ToBt(p.robot >= 0 ? Pose::Identity() : p.X_LP));
      if (p.robot >= 0) {
        world_.addCollisionObject(o.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
      } else {
        o->setCollisionFlags(o->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
        world_.addCollisionObject(o.get(), btBroadphaseProxy::StaticFilter,
                                  btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
        o->setActivationState(ISLAND_SLEEPING);
      }
      shapes_.push_back(std::move(s));
      objects_[p.id] = std::move(o);
    }
    pairs_.reserve(ps.moving.size() * ps.prims.size());
    btAlignedAllocSetCustom(&CountingAlloc, &CountingFree);
  }
  ~BulletPeer() override {
    for (auto& o : objects_) world_.removeCollisionObject(o.get());
  }

  const char* Name() const override { return "Bullet 3.24 (btDbvtBroadphase, double)"; }

  void Step(std::span<const double> q) override {
    kin_.Update(q);
    for (int id : ps_.moving) {
      const PeerPrim& p = ps_.prims[id];
      objects_[id]->setWorldTransform(ToBt(kin_.X_WL(p.robot, p.link) * p.X_LP));
    }
    world_.performDiscreteCollisionDetection();
    pairs_.clear();
    const int nm = dispatcher_.getNumManifolds();
    for (int i = 0; i < nm; ++i) {
      btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(i);
      bool touching = false;
      for (int j = 0; j < m->getNumContacts(); ++j) touching = touching || m->getContactPoint(j).getDistance() <= 0;
      if (touching) {
        const int a = m->getBody0()->getUserIndex(), b = m->getBody1()->getUserIndex();
        pairs_.emplace_back(std::min(a, b), std::max(a, b));
      }
      m->clearManifold();
    }
    std::sort(pairs_.begin(), pairs_.end());
  }

  std::span<const std::pair<int, int>> Pairs() const override { return pairs_; }
  long ForeignAllocations() const override { return g_bullet_allocs.load(); }

 private:
  struct Filter : btOverlapFilterCallback {
    const PeerScene* ps = nullptr;
    bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
      if (!(p0->m_collisionFilterGroup & p1->m_collisionFilterMask) || !(p1->m_collisionFilterGroup & p0->m_collisionFilterMask))
        return false;
      const int a = static_cast<btCollisionObject*>(p0->m_clientObject)->getUserIndex();
      const int b = static_cast<btCollisionObject*>(p1->m_clientObject)->getUserIndex();
      return !ps->Compatible(a, b);
    }
  };

  const PeerScene& ps_;
  PeerKinematics kin_;
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btCollisionWorld world_;
  Filter filter_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
  std::vector<std::pair<int, int>> pairs_;
};

}  // namespace

std::unique_ptr<Peer> MakeBulletPeer(const PeerScene& ps) { return std::make_unique<BulletPeer>(ps); }

}  // namespace octoguard::bench
