#include "envs/bullet/engines.h"

#include <cmath>
#include <cstdlib>
#include <new>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

static_assert(sizeof(btScalar) == sizeof(double), "link the double-precision Bullet (pkg-config bullet-float64)");

namespace cipg::bullet {

namespace {

// Bullet's allocator returns what malloc returns and uses it unchecked: out of memory (a large
// VectorEnv under RLIMIT_AS) it wrote through a null pointer (SIGSEGV). Every Bullet allocation
// goes through this one instead, which throws std::bad_alloc (a MemoryError in Python) before
// Bullet can use the null pointer.
void* checked_bullet_alloc(size_t size) {
  void* p = std::malloc(size);
  if (p == nullptr && size != 0) throw std::bad_alloc();
  return p;
}
void bullet_free(void* p) { std::free(p); }
const bool kCheckedAllocator = [] {
  btAlignedAllocSetCustom(checked_bullet_alloc, bullet_free);
  return true;
}();

// The collision machinery every Bullet world needs; nothing here ever collides, so the pools that
// btDefaultCollisionConfiguration preallocates (4096 manifolds and algorithms, 7.2 MB) are cut to
// one element each.
struct CollisionMachinery {
  static btDefaultCollisionConstructionInfo small_pools() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 1;
    info.m_defaultMaxCollisionAlgorithmPoolSize = 1;
    return info;
  }
  btDefaultCollisionConfiguration config_{small_pools()};
  btCollisionDispatcher dispatcher_{&config_};
  btDbvtBroadphase broadphase_;
};

// ------------------------------------------------------------------------------------------------
// Cart-pole. Frame: x along the track, y up (gravity -y), z out of the plane of motion. The pole's
// axis is its local +y; positive theta turns it from +y toward +x, a rotation by theta about -z.
// ------------------------------------------------------------------------------------------------

constexpr double kRodRadius = 0.02;  // m: only the rod's negligible inertia about its own axis uses it

// Principal inertia (kg m^2) of the pole about its centre: a uniform rod of length 2l about x and z.
btVector3 pole_inertia(const CartPoleBodies& p) {
  const double transverse = p.pole_mass * (2 * p.half_length) * (2 * p.half_length) / 12.0;
  const double axial = 0.5 * p.pole_mass * kRodRadius * kRodRadius;
  return {transverse, axial, transverse};
}

// Inertia of the cart as a box of 0.5 x 0.125 x 0.2 m (never used: the cart does not rotate).
btVector3 cart_inertia(const CartPoleBodies& p) {
  btVector3 inertia;
  btBoxShape(btVector3(0.25, 0.0625, 0.1)).calculateLocalInertia(p.cart_mass, inertia);
  return inertia;
}

// Featherstone articulated body: fixed base, link 0 the cart on a prismatic joint along +x, link 1
// the pole on a revolute joint about -z at the cart's centre. The joint coordinates are exactly
// (x, theta), so state in and out is a copy.
class MultibodyCartPole final : public CartPoleEngine, CollisionMachinery {
 public:
  explicit MultibodyCartPole(const CartPoleBodies& p)
      : body_(2, 0.0, btVector3(0, 0, 0), /*fixedBase=*/true, /*canSleep=*/false),
        world_(&dispatcher_, &broadphase_, &solver_, &config_) {
    const btQuaternion identity = btQuaternion::getIdentity();
    body_.setupPrismatic(0, p.cart_mass, cart_inertia(p), -1, identity, btVector3(1, 0, 0), btVector3(0, 0, 0),
                         btVector3(0, 0, 0), true);
    body_.setupRevolute(1, p.pole_mass, pole_inertia(p), 0, identity, btVector3(0, 0, -1), btVector3(0, 0, 0),
                        btVector3(0, p.half_length, 0), true);
    body_.finalizeMultiDof();
    body_.setLinearDamping(0);   // btMultiBody defaults to 0.04
    body_.setAngularDamping(0);  // btMultiBody defaults to 0.04
    body_.setCanSleep(false);
    body_.setHasSelfCollision(false);
    world_.setGravity(btVector3(0, -p.gravity, 0));
    world_.addMultiBody(&body_);
  }
  ~MultibodyCartPole() override { world_.removeMultiBody(&body_); }

  void write(const CartPoleState& s) override {
    body_.setBaseVel(btVector3(0, 0, 0));
    body_.setBaseOmega(btVector3(0, 0, 0));
    body_.setJointPos(0, s.x);
    body_.setJointVel(0, s.x_dot);
    body_.setJointPos(1, s.theta);
    body_.setJointVel(1, s.theta_dot);
    body_.clearForcesAndTorques();
  }

  void step(double force, double h) override {
    // the world clears multibody forces after every internal step, so the force goes in per step
    body_.addJointTorque(0, force);  // generalised force of the prismatic joint: N along +x
    world_.stepSimulation(h, 1, h);
  }

  CartPoleState read() const override {
    return {body_.getJointPos(1), body_.getJointVel(1), body_.getJointPos(0), body_.getJointVel(0)};
  }

 private:
  btMultiBody body_;
  btMultiBodyConstraintSolver solver_;
  btMultiBodyDynamicsWorld world_;
};

// Maximal coordinates: two free rigid bodies, the cart held on the x axis by a slider (its rotation
// about the slider axis locked, translation free, no limit, no motor) and the pole pinned to the
// cart's centre by a hinge about z. No collision filter bit is set, so nothing ever collides.
class RigidBodyCartPole final : public CartPoleEngine, CollisionMachinery {
 public:
  RigidBodyCartPole(const CartPoleBodies& p, int iterations)
      : half_length_(p.half_length),
        cart_shape_(btVector3(0.25, 0.0625, 0.1)),
        pole_shape_(btVector3(kRodRadius, p.half_length, kRodRadius)),
        cart_(btRigidBody::btRigidBodyConstructionInfo(p.cart_mass, nullptr, &cart_shape_, cart_inertia(p))),
        pole_(btRigidBody::btRigidBodyConstructionInfo(p.pole_mass, nullptr, &pole_shape_, pole_inertia(p))),
        world_(&dispatcher_, &broadphase_, &solver_, &config_) {
    world_.setGravity(btVector3(0, -p.gravity, 0));
    world_.getSolverInfo().m_numIterations = iterations;
    for (btRigidBody* b : {&cart_, &pole_}) {
      b->setActivationState(DISABLE_DEACTIVATION);
      b->setDamping(0, 0);
      b->setFriction(0);
      world_.addRigidBody(b, 0, 0);  // group 0, mask 0: no broadphase pair
    }
    write({0, 0, 0, 0});
    // the slider's world frame is the cart's frame at the origin; its axis is the frame's x axis
    slider_ = std::make_unique<btSliderConstraint>(cart_, btTransform::getIdentity(), true);
    slider_->setLowerLinLimit(1);  // lower > upper: free translation
    slider_->setUpperLinLimit(-1);
    slider_->setLowerAngLimit(0);  // rotation about the axis locked
    slider_->setUpperAngLimit(0);
    hinge_ = std::make_unique<btHingeConstraint>(cart_, pole_, btVector3(0, 0, 0), btVector3(0, -p.half_length, 0),
                                                 btVector3(0, 0, 1), btVector3(0, 0, 1));
    world_.addConstraint(slider_.get(), true);
    world_.addConstraint(hinge_.get(), true);
  }
  ~RigidBodyCartPole() override {
    world_.removeConstraint(hinge_.get());
    world_.removeConstraint(slider_.get());
    world_.removeRigidBody(&pole_);
    world_.removeRigidBody(&cart_);
  }

  void write(const CartPoleState& s) override {
    const double st = std::sin(s.theta), ct = std::cos(s.theta);
    cart_.setCenterOfMassTransform(btTransform(btQuaternion::getIdentity(), btVector3(s.x, 0, 0)));
    cart_.setLinearVelocity(btVector3(s.x_dot, 0, 0));
    cart_.setAngularVelocity(btVector3(0, 0, 0));
    // pole centre = pivot + l (sin th, cos th); its velocity adds l th_d (cos th, -sin th)
    pole_.setCenterOfMassTransform(btTransform(btQuaternion(btVector3(0, 0, -1), s.theta),
                                               btVector3(s.x + half_length_ * st, half_length_ * ct, 0)));
    pole_.setLinearVelocity(btVector3(s.x_dot + half_length_ * ct * s.theta_dot, -half_length_ * st * s.theta_dot, 0));
    pole_.setAngularVelocity(btVector3(0, 0, -s.theta_dot));
    cart_.clearForces();
    pole_.clearForces();
  }

  void step(double force, double h) override {
    cart_.applyCentralForce(btVector3(force, 0, 0));
    world_.stepSimulation(h, 1, h);
  }

  CartPoleState read() const override {
    const btVector3 axis = pole_.getWorldTransform().getBasis().getColumn(1);
    return {std::atan2(axis.x(), axis.y()), -pole_.getAngularVelocity().z(), cart_.getCenterOfMassPosition().x(),
            cart_.getLinearVelocity().x()};
  }

 private:
  double half_length_;
  btBoxShape cart_shape_;
  btBoxShape pole_shape_;
  btRigidBody cart_;
  btRigidBody pole_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  std::unique_ptr<btSliderConstraint> slider_;
  std::unique_ptr<btHingeConstraint> hinge_;
};

}  // namespace

std::unique_ptr<CartPoleEngine> make_multibody_cartpole(const CartPoleBodies& b) {
  return std::make_unique<MultibodyCartPole>(b);
}

std::unique_ptr<CartPoleEngine> make_rigid_body_cartpole(const CartPoleBodies& b, int iterations) {
  return std::make_unique<RigidBodyCartPole>(b, iterations);
}

// ------------------------------------------------------------------------------------------------
// Acrobot. Frame: y up (gravity -y), the plane of motion x-y, both joint axes +z. Each link's
// local -y points from its joint to its far end, so at zero angles both hang straight down and a
// positive joint angle turns the link from -y toward +x (a right-handed rotation about +z), which
// is Gymnasium's theta (the tip of the first link at l1 (sin th1, -cos th1)).
// ------------------------------------------------------------------------------------------------

struct AcrobotEngine::World : CollisionMachinery {
  explicit World(const AcrobotParams& p)
      : body(2, 0.0, btVector3(0, 0, 0), /*fixedBase=*/true, /*canSleep=*/false),
        world(&dispatcher_, &broadphase_, &solver, &config_) {
    const btQuaternion identity = btQuaternion::getIdentity();
    const btVector3 axis(0, 0, 1);
    // Only the inertia about the joint axis (z) enters planar motion about principal axes; the
    // other two components are set equal to it (a valid inertia, never excited).
    const btVector3 inertia_1(p.link_moi_1, p.link_moi_1, p.link_moi_1);
    const btVector3 inertia_2(p.link_moi_2, p.link_moi_2, p.link_moi_2);
    // link 0: pivot at the base origin, centre of mass lc1 below it
    body.setupRevolute(0, p.link_mass_1, inertia_1, -1, identity, axis, btVector3(0, 0, 0),
                       btVector3(0, -p.link_com_1, 0), true);
    // link 1: its joint at the far end of link 0 (l1 - lc1 beyond link 0's centre), centre lc2 beyond
    body.setupRevolute(1, p.link_mass_2, inertia_2, 0, identity, axis, btVector3(0, -(p.link_length_1 - p.link_com_1), 0),
                       btVector3(0, -p.link_com_2, 0), true);
    body.finalizeMultiDof();
    body.setLinearDamping(0);   // btMultiBody defaults to 0.04
    body.setAngularDamping(0);  // btMultiBody defaults to 0.04
    body.setCanSleep(false);
    body.setHasSelfCollision(false);
    world.setGravity(btVector3(0, -p.gravity, 0));
    world.addMultiBody(&body);
  }
  ~World() { world.removeMultiBody(&body); }

  btMultiBody body;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world;
};

AcrobotEngine::AcrobotEngine(const AcrobotParams& p) : world_(std::make_unique<World>(p)) {}

AcrobotEngine::~AcrobotEngine() = default;

void AcrobotEngine::write(const AcrobotState& s) {
  btMultiBody& b = world_->body;
  b.setBaseVel(btVector3(0, 0, 0));
  b.setBaseOmega(btVector3(0, 0, 0));
  b.setJointPos(0, s.theta1);
  b.setJointPos(1, s.theta2);
  b.setJointVel(0, s.dtheta1);
  b.setJointVel(1, s.dtheta2);
  b.clearForcesAndTorques();
}

void AcrobotEngine::step(double torque, double h) {
  // the world clears multibody forces after every internal step, so the torque goes in per step
  world_->body.addJointTorque(1, torque);  // generalised force of the second joint: N m about +z
  world_->world.stepSimulation(h, 1, h);
}

AcrobotState AcrobotEngine::read() const {
  const btMultiBody& b = world_->body;
  return {b.getJointPos(0), b.getJointPos(1), b.getJointVel(0), b.getJointVel(1)};
}

}  // namespace cipg::bullet
