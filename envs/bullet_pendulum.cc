#include "envs/bullet_pendulum.h"

#include <cmath>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "core/error.h"

static_assert(sizeof(btScalar) == sizeof(double), "link the double-precision Bullet (pkg-config bullet-float64)");

namespace cipg {

void BulletPendulumParams::bind(ParamList& p) {
  PendulumParams::bind(p, "Bullet fixed steps (semi-implicit Euler) per control step");
  p.choice("formulation", formulation, {"multibody", "rigid_body"},
           "Bullet model: multibody (Featherstone, reduced coordinates) or rigid_body (slider + hinge constraints)");
  p.integer("solver_iterations", solver_iterations, "", "sequential-impulse iterations per Bullet step (rigid_body)",
            {1, 10000});
}

// Frame: x along the track, y up (gravity -y), z out of the plane of motion. The pole's axis is its
// local +y; positive theta turns it from +y toward +x, a rotation by theta about -z.
class BulletPendulum::Engine {
 public:
  virtual ~Engine() = default;
  /// Places cart and pole in state `s` at rest of any solver history.
  virtual void write(const CartPoleState& s) = 0;
  /// Advances one Bullet step of `h` seconds with `force` (N) on the cart along +x.
  virtual void step(double force, double h) = 0;
  /// Reads the current state.
  virtual CartPoleState read() const = 0;

 protected:
  // The collision machinery every Bullet world needs; nothing here ever collides, so the pools that
  // btDefaultCollisionConfiguration preallocates (4096 manifolds and algorithms, 7.2 MB) are
  // cut to one element each.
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

namespace {

constexpr double kRodRadius = 0.02;  // m: only the rod's negligible inertia about its own axis uses it

// Principal inertia (kg m^2) of the pole about its centre: a uniform rod of length 2l about x and z.
btVector3 pole_inertia(const PendulumParams& p) {
  const double transverse = p.pole_mass * (2 * p.half_length) * (2 * p.half_length) / 12.0;
  const double axial = 0.5 * p.pole_mass * kRodRadius * kRodRadius;
  return {transverse, axial, transverse};
}

// Inertia of the cart as a box of 0.5 x 0.125 x 0.2 m (never used: the cart does not rotate).
btVector3 cart_inertia(const PendulumParams& p) {
  btVector3 inertia;
  btBoxShape(btVector3(0.25, 0.0625, 0.1)).calculateLocalInertia(p.cart_mass, inertia);
  return inertia;
}

// Featherstone articulated body: fixed base, link 0 the cart on a prismatic joint along +x, link 1
// the pole on a revolute joint about -z at the cart's centre. The joint coordinates are exactly
// (x, theta), so state in and out is a copy.
class MultibodyEngine final : public BulletPendulum::Engine {
 public:
  explicit MultibodyEngine(const PendulumParams& p)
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
  ~MultibodyEngine() override { world_.removeMultiBody(&body_); }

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
class RigidBodyEngine final : public BulletPendulum::Engine {
 public:
  RigidBodyEngine(const PendulumParams& p, int iterations)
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
  ~RigidBodyEngine() override {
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

BulletPendulum::BulletPendulum(const BulletPendulumParams& params)
    : params_(params), spec_(pendulum_spec(params, "bullet")) {
  if (params_.formulation == "multibody") {
    engine_ = std::make_unique<MultibodyEngine>(params_);
  } else if (params_.formulation == "rigid_body") {
    engine_ = std::make_unique<RigidBodyEngine>(params_, params_.solver_iterations);
  } else {
    throw InputError("pendulum (bullet): formulation '" + params_.formulation +
                     "' is invalid; expected one of: multibody, rigid_body");
  }
  engine_->write(state_);
}

BulletPendulum::~BulletPendulum() = default;

void BulletPendulum::get_state(std::span<double> state) const { write_cartpole_state(state_, state); }

void BulletPendulum::observe(std::span<double> observation) const { write_cartpole_observation(state_, observation); }

void BulletPendulum::write_state(std::span<const double> state) {
  state_ = read_cartpole_state(state);
  engine_->write(state_);
  last_force_ = 0;
}

void BulletPendulum::sample_state(Rng& rng, std::span<double> state) const {
  pendulum_sample_state(params_, rng, state);
}
void BulletPendulum::sample_start_state(Rng& rng, std::span<double> state) const {
  pendulum_start_state(params_, rng, state);
}

StepResult BulletPendulum::advance(int action) {
  last_force_ = pendulum_force(params_, action, rng());
  const double h = params_.dt / params_.substeps;
  for (int i = 0; i < params_.substeps; ++i) engine_->step(last_force_, h);
  state_ = engine_->read();
  StepResult r;
  r.terminated = std::fabs(state_.theta) > params_.failure_angle;
  r.reward = r.terminated ? -1.0 : 0.0;
  r.applied_input = last_force_;
  return r;
}

void BulletPendulum::describe(Scene& scene) const { describe_cartpole(params_, state_, last_force_, scene); }

}  // namespace cipg
