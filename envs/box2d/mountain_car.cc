#include "envs/box2d/mountain_car.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include <box2d/box2d.h>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/thread_pool.h"
#include "envs/batch_env.h"

namespace cipg {

void Box2DMountainCarParams::bind(ParamList& p) {
  MountainCarParams::bind(p);
  p.real("metres_per_unit", metres_per_unit, "m/unit", "world metres per model unit of position", {0.01, 1000});
  p.real("hill_amplitude", hill_amplitude, "unit", "hill height amplitude A of A sin(f x)", {1e-6, 10});
  p.real("gravity", gravity, "m/s^2", "gravitational acceleration of the world", {1e-6, 1000});
  p.real("car_radius", car_radius, "m", "radius of the car's circle", {0.01, 100});
  p.choice("hill_shape", hill_shape, {"tangent", "chain"},
           "the hill in the world: one edge tangent to it under the car, re-laid before every Box2D step, "
           "or a chain of terrain_segments edges");
  p.integer("terrain_segments", terrain_segments, "", "edges of the hill's chain shape (hill_shape = chain)",
            {8, 100000});
  p.integer("substeps", substeps, "", "Box2D steps per control step", {1, 100000});
  p.integer("velocity_iterations", velocity_iterations, "", "Box2D velocity iterations per Box2D step", {1, 1000});
  p.integer("position_iterations", position_iterations, "", "Box2D position iterations per Box2D step", {0, 1000});
  p.choice("thrust_mode", thrust_mode, {"impulse", "force"},
           "engine timing: one impulse at the step's start (eq. 33's kick) or a constant force over the step");
}

double Box2DMountainCarParams::seconds_per_step() const {
  return std::sqrt(gravity_term * metres_per_unit / (gravity * hill_amplitude * hill_frequency));
}

// Geometry and scale of one world, all in double; Box2D gets floats at the boundary.
namespace {

struct Hill {
  double s, A, f;  // metres per unit, amplitude (units), frequency (1/unit)

  /// Height (m) of the path of the car's centre above world X (m).
  double centre_y(double X) const { return s * A * std::sin(f * X / s); }
  /// Slope dY/dX of that path (dimensionless; the same in model units).
  double slope(double X) const { return A * f * std::cos(f * X / s); }
  /// d^2Y/dX^2 of that path (1/m).
  double curvature(double X) const { return -A * f * f / s * std::sin(f * X / s); }
};

}  // namespace

// Cars on the hill of one world. Lane k of a world is one car on its own (tangent mode) edge of
// the hill; the wall (and, in chain mode, the chain) is shared. Cars touch neither each other nor
// another car's edge (LaneFilter), and Box2D solves every car in an island of its own, so a car
// moves as it would alone in the world: the bodies are created in the order of a one-car world
// (every edge, the wall, then the cars), a car's Box2D step uses only its own bodies and contacts,
// and its contacts are solved in the order they were made. The one exception: when Box2D finds a
// car's contacts with its edge and with the wall in the same pass (only when the car is placed
// within reach of the wall), it makes them in the order its broadphase tree returns them, and that
// tree holds every lane's shapes.
class Box2DMountainCarDynamics::World {
 public:
  World(const Box2DMountainCarParams& p, int lanes);

  /// Replaces lane k's car by a new one at model position x with horizontal velocity u (m/s) along the hill.
  void place(int k, double x, double u);
  /// Places lane k's car in model state (x, v) (see Box2DMountainCarDynamics::write).
  void write(int k, double x, double v);
  struct Outcome {
    double centre_x = 0;        // m: the car's centre after the step
    bool hit_wall = false;      // the car touched the wall during the step
    bool against_wall = false;  // ... and still touched it in the last Box2D step
  };
  /// One control step of every car, lane k under thrust[k] in {-1, 0, 1}; writes out[k].
  void step(const double* thrust, Outcome* out);
  /// Lane k's car centre X (m).
  double centre_x(int k) const { return static_cast<double>(lanes_[static_cast<size_t>(k)].car->GetPosition().x); }
  /// Box2D steps after which lane k's car touched neither the hill nor the wall.
  long airborne_substeps(int k) const { return lanes_[static_cast<size_t>(k)].airborne; }
  /// Number of cars.
  int lanes() const { return static_cast<int>(lanes_.size()); }

  Hill hill;
  double tau;        // s per control step
  double h;          // s per Box2D step
  double speed_cap;  // m/s: governor on the horizontal speed

 private:
  struct Lane {
    b2Body* car = nullptr;
    b2Body* terrain = nullptr;      // hill_shape = tangent: the body of the lane's edge
    b2Fixture* tangent = nullptr;   // hill_shape = tangent: the lane's edge of the hill
    long airborne = 0;
  };
  struct Contact {
    bool hill = false, wall = false;
  };
  // Fixture user data: lane k + 1 on a car and its edge, 0 on what every car touches.
  class LaneFilter final : public b2ContactFilter {
   public:
    bool ShouldCollide(b2Fixture* a, b2Fixture* b) override {
      const uintptr_t la = a->GetUserData().pointer, lb = b->GetUserData().pointer;
      return (la == 0 || lb == 0 || la == lb) && b2ContactFilter::ShouldCollide(a, b);
    }
  };
  /// What lane k's car touches.
  Contact contact(const Lane& lane) const;
  /// Scales the velocity down so that the horizontal speed stays within speed_cap.
  void govern(b2Body* car) const;
  /// hill_shape = tangent: lays lane k's edge tangent to the surface under its car for the next Box2D step.
  void lay_tangent(const Lane& lane) const;

  const Box2DMountainCarParams& p_;
  bool impulse_;  // thrust_mode == "impulse"
  LaneFilter filter_;
  b2World world_;
  b2Body* chain_ = nullptr;       // hill_shape = chain: the body of the shared chain
  b2Body* wall_ = nullptr;
  std::vector<Lane> lanes_;
  double contact_distance_;       // m: centre-to-terrain distance of the resting car
  double tangent_reach_;          // m: half-length of the tangent edge
};

Box2DMountainCarDynamics::World::World(const Box2DMountainCarParams& p, int lanes)
    : hill{p.metres_per_unit, p.hill_amplitude, p.hill_frequency},
      tau(p.seconds_per_step()),
      h(tau / p.substeps),
      speed_cap(p.max_speed * p.metres_per_unit / tau),
      p_(p),
      impulse_(p.thrust_mode == "impulse"),
      world_(b2Vec2(0.0f, static_cast<float>(-p.gravity))),
      lanes_(static_cast<size_t>(lanes)),
      // Box2D pushes a contact out only below -b2_linearSlop of separation (edges carry a skin of
      // b2_polygonRadius), so a resting car sits between r + skin - slop and r + skin; use the middle
      contact_distance_(p.car_radius + b2_polygonRadius - 0.5 * b2_linearSlop),
      // Box2D computes a step's contact manifolds once, in the collision pass at the step's start,
      // from the shapes within contact distance (radius + skin) of the circle then; the solver then
      // works on each manifold's plane. So the hill within radius + skin of the centre, plus the X
      // offset of the surface point under it (contact distance x slope) and one slop, is all a step uses.
      tangent_reach_(p.car_radius + b2_polygonRadius + b2_linearSlop +
                     contact_distance_ * p.hill_amplitude * p.hill_frequency) {
  world_.SetAllowSleeping(false);
  world_.SetContinuousPhysics(false);  // at most max_speed * s / substeps per Box2D step: no tunnelling
  world_.SetContactFilter(&filter_);

  // Terrain: the inner parallel curve, at contact_distance_, of the centre's path Y = s A sin(f X / s),
  // so that a circle resting on it has its centre on the path; solid below (one-sided edges, vertices
  // right to left). Either one edge per car tangent to that curve under it, re-laid by lay_tangent()
  // before every Box2D step, or one chain of n edges reaching 0.1 units beyond the goal and the wall.
  b2BodyDef ground;
  b2FixtureDef terrain_fixture;
  terrain_fixture.friction = 0.0f;
  terrain_fixture.restitution = 0.0f;
  if (p.hill_shape == "tangent") {
    b2EdgeShape edge;  // any edge: lay_tangent() places it before the first step
    edge.SetOneSided(b2Vec2(1, 0), b2Vec2(0, 0), b2Vec2(-1, 0), b2Vec2(-2, 0));
    terrain_fixture.shape = &edge;
    for (size_t k = 0; k < lanes_.size(); ++k) {
      terrain_fixture.userData.pointer = k + 1;
      lanes_[k].terrain = world_.CreateBody(&ground);
      lanes_[k].tangent = lanes_[k].terrain->CreateFixture(&terrain_fixture);
    }
  } else {
    const double x_lo = hill.s * (p.min_position - 0.1), x_hi = hill.s * (p.goal_position + 0.1);
    const int n = p.terrain_segments;
    auto terrain_point = [&](double X) {
      const double slope = hill.slope(X), norm = std::sqrt(1 + slope * slope);
      return b2Vec2(static_cast<float>(X + contact_distance_ * slope / norm),
                    static_cast<float>(hill.centre_y(X) - contact_distance_ / norm));
    };
    std::vector<b2Vec2> vertices;
    vertices.reserve(static_cast<size_t>(n) + 1);
    const double dx = (x_hi - x_lo) / n;
    for (int i = 0; i <= n; ++i) vertices.push_back(terrain_point(x_hi - i * dx));
    b2ChainShape chain;
    chain.CreateChain(vertices.data(), n + 1, terrain_point(x_hi + dx), terrain_point(x_lo - dx));
    terrain_fixture.shape = &chain;
    chain_ = world_.CreateBody(&ground);
    chain_->CreateFixture(&terrain_fixture);
  }

  // Wall: a static box 2 m thick whose right face stops the resting car's centre at X = s min_position.
  // A thin edge would let a fast car (up to max_speed s / substeps = 0.7 m per Box2D step) pass
  // through it without continuous collision; the box's depth always pushes the car back out to the right.
  const double wall_face = hill.s * p.min_position - contact_distance_;
  const double wall_y = hill.centre_y(hill.s * p.min_position);
  b2PolygonShape box;
  box.SetAsBox(1.0f, 2.0f, b2Vec2(static_cast<float>(wall_face - 1.0), static_cast<float>(wall_y)), 0.0f);
  wall_ = world_.CreateBody(&ground);
  b2FixtureDef wall_fixture;
  wall_fixture.shape = &box;
  wall_fixture.friction = 0.0f;
  wall_fixture.restitution = 0.0f;
  wall_->CreateFixture(&wall_fixture);

  for (int k = 0; k < lanes; ++k) place(k, -0.5, 0.0);
}

void Box2DMountainCarDynamics::World::place(int k, double x, double u) {
  // A new body has no contacts and hence no warm-start impulses: the step after set_state does not
  // depend on what happened before it.
  Lane& lane = lanes_[static_cast<size_t>(k)];
  if (lane.car) world_.DestroyBody(lane.car);
  const double X = hill.s * x;
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position.Set(static_cast<float>(X), static_cast<float>(hill.centre_y(X)));
  def.fixedRotation = true;  // a slider, not a wheel: no rolling inertia
  def.allowSleep = false;
  def.linearVelocity.Set(static_cast<float>(u), static_cast<float>(u * hill.slope(X)));
  lane.car = world_.CreateBody(&def);
  b2CircleShape circle;
  circle.m_radius = static_cast<float>(p_.car_radius);
  b2FixtureDef fixture;
  fixture.shape = &circle;
  fixture.density = static_cast<float>(1.0 / (3.141592653589793 * p_.car_radius * p_.car_radius));  // about 1 kg
  fixture.friction = 0.0f;
  fixture.restitution = 0.0f;
  fixture.userData.pointer = static_cast<uintptr_t>(k) + 1;
  lane.car->CreateFixture(&fixture);
}

void Box2DMountainCarDynamics::World::write(int k, double x, double v) {
  // v is the displacement over a step (a mean velocity); Box2D's semi-implicit Euler stores the
  // velocity half a Box2D step back. Both differ from the velocity at x by half a step of the
  // bead's acceleration (per step^2, from the hill's slope and curvature and gravity):
  //   a = -(g h' + h' h'' v^2) / (1 + h'^2),  g = gravity tau^2 / s,
  // so the car starts with v + (1 - 1/substeps) a / 2 units per step.
  const double X = hill.s * x;
  const double slope = hill.slope(X), curvature = hill.curvature(X) * hill.s;  // per unit
  const double g = p_.gravity * tau * tau / hill.s;
  const double accel = -(g * slope + slope * curvature * v * v) / (1 + slope * slope);
  const double u = v + (1.0 - 1.0 / p_.substeps) * 0.5 * accel;
  place(k, x, u * hill.s / tau);
}

void Box2DMountainCarDynamics::World::lay_tangent(const Lane& lane) const {
  // The tangent at the surface point under the path point (X, s A sin(f X / s)): that point is
  // contact_distance_ below it along the normal (-slope, 1) / norm; the edge runs tangent_reach_ to
  // either side, with collinear ghost vertices (no corner for the circle to catch on).
  const double X = static_cast<double>(lane.car->GetPosition().x);
  const double slope = hill.slope(X), norm = std::sqrt(1 + slope * slope);
  const double qx = X + contact_distance_ * slope / norm, qy = hill.centre_y(X) - contact_distance_ / norm;
  const double tx = tangent_reach_ / norm, ty = tangent_reach_ * slope / norm;
  auto along = [&](double k) { return b2Vec2(static_cast<float>(qx + k * tx), static_cast<float>(qy + k * ty)); };
  static_cast<b2EdgeShape*>(lane.tangent->GetShape())->SetOneSided(along(2), along(1), along(-1), along(-2));
  // a static body's broadphase proxies follow a changed shape only when the body is placed again
  lane.terrain->SetTransform(lane.terrain->GetPosition(), 0.0f);
}

void Box2DMountainCarDynamics::World::govern(b2Body* car) const {
  const b2Vec2 v = car->GetLinearVelocity();
  const double vx = std::fabs(static_cast<double>(v.x));
  if (vx > speed_cap) car->SetLinearVelocity(static_cast<float>(speed_cap / vx) * v);
}

Box2DMountainCarDynamics::World::Contact Box2DMountainCarDynamics::World::contact(const Lane& lane) const {
  Contact c;
  for (const b2ContactEdge* e = lane.car->GetContactList(); e; e = e->next) {
    if (!e->contact->IsTouching()) continue;
    if (e->other == wall_) c.wall = true;
    if (e->other == lane.terrain || (chain_ && e->other == chain_)) c.hill = true;
  }
  return c;
}

void Box2DMountainCarDynamics::World::step(const double* thrust, Outcome* out) {
  // the engine changes the horizontal velocity by thrust_gain units per step, per step
  const float hf = static_cast<float>(h);
  for (size_t k = 0; k < lanes_.size(); ++k) {
    out[k] = Outcome{};
    if (impulse_ && thrust[k] != 0) {
      b2Body* car = lanes_[k].car;
      const double kick = p_.thrust_gain * thrust[k] * hill.s / tau;  // m/s
      car->ApplyLinearImpulseToCenter(b2Vec2(car->GetMass() * static_cast<float>(kick), 0.0f), true);
      govern(car);
    }
  }
  for (int i = 0; i < p_.substeps && !substep_interrupted(i); ++i) {
    for (size_t k = 0; k < lanes_.size(); ++k) {
      const Lane& lane = lanes_[k];
      if (lane.tangent) lay_tangent(lane);
      if (!impulse_) {  // the world clears forces after every Step
        const double kick = p_.thrust_gain * thrust[k] * hill.s / tau;  // m/s
        lane.car->ApplyForceToCenter(b2Vec2(lane.car->GetMass() * static_cast<float>(kick / tau), 0.0f), true);
      }
    }
    world_.Step(hf, p_.velocity_iterations, p_.position_iterations);
    for (size_t k = 0; k < lanes_.size(); ++k) {
      Lane& lane = lanes_[k];
      govern(lane.car);
      const Contact c = contact(lane);  // touching flags as of this Step's collision pass
      out[k].hit_wall = out[k].hit_wall || c.wall;
      out[k].against_wall = c.wall;
      if (!c.wall && !c.hill) ++lane.airborne;
    }
  }
  for (size_t k = 0; k < lanes_.size(); ++k) out[k].centre_x = centre_x(static_cast<int>(k));
}

namespace {

void validate(const Box2DMountainCarParams& p) {
  const std::string where = "mountain_car (box2d): ";
  require_input(p.gravity_term > 0 && p.hill_amplitude > 0 && p.hill_frequency > 0,
                where + "gravity_term = " + format_double(p.gravity_term) +
                    " is invalid here: the Box2D world takes its time scale tau = sqrt(gravity_term s / (g A f)) "
                    "from it, so gravity_term, hill_amplitude and hill_frequency must be > 0");
  const double span = p.metres_per_unit * (p.goal_position - p.min_position + 0.2);
  require_input(span / p.terrain_segments > 4 * b2_linearSlop,
                where + "terrain_segments too many for the track: edges must be longer than " +
                    format_double(4 * b2_linearSlop) + " m");
  require_input(p.max_speed * p.metres_per_unit / p.substeps < 0.5 * b2_maxTranslation,
                where + "the car would move more than " + format_double(0.5 * b2_maxTranslation) +
                    " m per Box2D step at max_speed; raise substeps or lower metres_per_unit");
  const double max_curvature = p.hill_amplitude * p.hill_frequency * p.hill_frequency / p.metres_per_unit;
  require_input(max_curvature * (p.car_radius + b2_polygonRadius) < 0.5,
                where + "car_radius must stay below half the hill's radius of curvature");
}

// The car's model state after a control step that moved its centre from `before` to `after` (model units).
MountainCarState state_after(const MountainCarParams& p, double before, double after,
                             const Box2DMountainCarDynamics::World::Outcome& out) {
  MountainCarState n;
  n.x = std::clamp(after, p.min_position, p.goal_position);  // the goal test of the rules: x >= goal_position
  // eq. 33: the wall stops the car (v = 0). A car against the wall at the end of the step reports 0
  // (it may reach the wall in the last Box2D step, before a collision pass reports the contact, hence
  // also after <= min); one that hit the wall and left it again reports its displacement since the stop.
  if (out.against_wall || after <= p.min_position) {
    n.v = 0;
  } else {
    n.v = std::clamp(after - (out.hit_wall ? p.min_position : before), -p.max_speed, p.max_speed);
  }
  return n;
}

}  // namespace

Box2DMountainCarDynamics::Box2DMountainCarDynamics(const Params& p) {
  validate(p);
  world_ = std::make_unique<World>(p, 1);
}

Box2DMountainCarDynamics::~Box2DMountainCarDynamics() = default;

void Box2DMountainCarDynamics::write(const Params&, const MountainCarState& s) { world_->write(0, s.x, s.v); }

MountainCarState Box2DMountainCarDynamics::advance(const Params& p, const MountainCarState&, double thrust) {
  const double before = world_->centre_x(0) / world_->hill.s;
  World::Outcome out;
  world_->step(&thrust, &out);
  return state_after(p, before, out.centre_x / world_->hill.s, out);
}

long Box2DMountainCarDynamics::airborne_substeps() const { return world_->airborne_substeps(0); }

namespace {

// Cars per world of the batch: fixed, so that which cars share a world never depends on the number
// of threads (a car's motion does not depend on it either, but for the case named at World).
constexpr int kCarsPerWorld = 64;

// The batch of the Box2D car: lanes are cars in worlds of kCarsPerWorld cars, which share their
// world's wall (and chain), stepped world by world on the pool's threads. Lane i is car slot_[i]
// (world slot / kCarsPerWorld); swap_lanes exchanges the mapping. A car whose lane is not advanced
// while its world steps (a lane at or past `count`, or one restarting) moves with its world; it is
// marked stale and placed again from its lane's state before its lane is next advanced, as
// set_lane_state would place it.
class Box2DMountainCarBatch final : public BatchEnvironment {
 public:
  using World = Box2DMountainCarDynamics::World;

  Box2DMountainCarBatch(const Box2DMountainCarParams& p, EnvSpec spec, int capacity, int threads)
      : BatchEnvironment(std::move(spec), capacity),
        p_(p),
        slot_(static_cast<size_t>(capacity)),
        lane_(static_cast<size_t>(capacity)),
        rows_(2 * static_cast<size_t>(stride())),
        rngs_(static_cast<size_t>(capacity)),
        stale_(static_cast<size_t>(capacity)),
        active_(static_cast<size_t>(capacity)),
        thrust_(static_cast<size_t>(capacity)),
        before_(static_cast<size_t>(capacity)),
        out_(static_cast<size_t>(capacity)),
        pool_(std::clamp(threads, 1, (capacity + kCarsPerWorld - 1) / kCarsPerWorld)),
        body_([this](int begin, int end) {
          for (int w = begin; w < end; ++w) step_world(w);
        }) {
    validate(p_);
    for (int first = 0; first < capacity; first += kCarsPerWorld)
      worlds_.push_back(std::make_unique<World>(p_, std::min(kCarsPerWorld, capacity - first)));
    const MountainCarState start;  // every car starts where a new scalar environment's does
    for (int i = 0; i < capacity; ++i) {
      slot_[static_cast<size_t>(i)] = lane_[static_cast<size_t>(i)] = i;
      write_car(i, start);
    }
  }

  void get_lane_state(int lane, std::span<double> state) const override {
    state[0] = rows_[at(0, lane)];
    state[1] = rows_[at(1, lane)];
  }
  std::string_view kind() const override { return "engine"; }

 protected:
  void start_lane(int lane, uint64_t seed) override {
    rngs_[static_cast<size_t>(lane)].reseed(seed);
    continue_lane(lane);
  }
  void continue_lane(int lane) override {
    double state[2];
    MountainCarRules::start_state(p_, rngs_[static_cast<size_t>(lane)], state);
    write_lane(lane, state);
  }
  void write_lane(int lane, std::span<const double> state) override {
    rows_[at(0, lane)] = state[0];
    rows_[at(1, lane)] = state[1];
    write_car(slot_[static_cast<size_t>(lane)], MountainCarRules::read(state));
  }
  void advance(int count, std::span<const int> actions, const uint8_t* restart) override {
    std::fill(active_.begin(), active_.end(), uint8_t{0});
    std::fill(thrust_.begin(), thrust_.end(), 0.0);
    for (int i = 0; i < count; ++i) {
      if (restart && restart[i]) continue;  // a restarting lane draws nothing
      const auto car = static_cast<size_t>(slot_[static_cast<size_t>(i)]);
      active_[car] = 1;
      thrust_[car] = MountainCarRules::input(p_, actions[static_cast<size_t>(i)], rngs_[static_cast<size_t>(i)]);
    }
    pool_.run(static_cast<int>(worlds_.size()), body_);
    for (int i = 0; i < count; ++i) {
      if (restart && restart[i]) continue;
      const auto car = static_cast<size_t>(slot_[static_cast<size_t>(i)]);
      const MountainCarState n = state_after(p_, before_[car], out_[car].centre_x / p_.metres_per_unit, out_[car]);
      rows_[at(0, i)] = n.x;
      rows_[at(1, i)] = n.v;
      const bool done = MountainCarRules::terminal(p_, n);
      terminated_[static_cast<size_t>(i)] = done ? 1 : 0;
      reward_[static_cast<size_t>(i)] = MountainCarRules::reward(p_, done);
    }
  }
  void swap_model_lanes(int a, int b) override {
    for (int c = 0; c < 2; ++c) std::swap(rows_[at(c, a)], rows_[at(c, b)]);
    std::swap(rngs_[static_cast<size_t>(a)], rngs_[static_cast<size_t>(b)]);
    std::swap(slot_[static_cast<size_t>(a)], slot_[static_cast<size_t>(b)]);
    lane_[static_cast<size_t>(slot_[static_cast<size_t>(a)])] = a;
    lane_[static_cast<size_t>(slot_[static_cast<size_t>(b)])] = b;
  }
  const double* observation_row(int component) const override { return &rows_[at(component, 0)]; }

 private:
  size_t at(int component, int lane) const {
    return static_cast<size_t>(component) * static_cast<size_t>(stride()) + static_cast<size_t>(lane);
  }
  World& world_of(int car) { return *worlds_[static_cast<size_t>(car / kCarsPerWorld)]; }
  void write_car(int car, const MountainCarState& s) {
    world_of(car).write(car % kCarsPerWorld, s.x, s.v);
    stale_[static_cast<size_t>(car)] = 0;
  }
  // Steps world w if one of its cars' lanes is advanced: stale advanced cars are placed again from
  // their lanes' states first, and the cars not advanced become stale.
  void step_world(int w) {
    World& world = *worlds_[static_cast<size_t>(w)];
    const int first = w * kCarsPerWorld, cars = world.lanes();
    bool any = false;
    for (int k = 0; k < cars; ++k) any = any || active_[static_cast<size_t>(first + k)];
    if (!any) return;
    for (int k = 0; k < cars; ++k) {
      const auto car = static_cast<size_t>(first + k);
      if (active_[car] && stale_[car]) write_car(first + k, lane_state_of_car(first + k));
      before_[car] = world.centre_x(k) / p_.metres_per_unit;
    }
    world.step(&thrust_[static_cast<size_t>(first)], &out_[static_cast<size_t>(first)]);
    for (int k = 0; k < cars; ++k) stale_[static_cast<size_t>(first + k)] = active_[static_cast<size_t>(first + k)] ? 0 : 1;
  }
  MountainCarState lane_state_of_car(int car) const {
    const int lane = lane_[static_cast<size_t>(car)];
    return {rows_[at(0, lane)], rows_[at(1, lane)]};
  }

  Box2DMountainCarParams p_;  // the worlds keep a reference to it
  std::vector<std::unique_ptr<World>> worlds_;
  std::vector<int> slot_;          // per lane: its car (world slot / kCarsPerWorld, car slot % kCarsPerWorld)
  std::vector<int> lane_;          // per car: its lane
  std::vector<double> rows_;       // x and v rows (the state and the observation)
  std::vector<Rng> rngs_;          // per lane
  std::vector<uint8_t> stale_;     // per car: moved by its world while its lane was not advanced
  std::vector<uint8_t> active_;    // per car: its lane is advanced in this step
  std::vector<double> thrust_;     // per car: the thrust of this step
  std::vector<double> before_;     // per car: its position (model units) before this step
  std::vector<World::Outcome> out_;  // per car: this step's outcome
  WorkerPool pool_;
  std::function<void(int, int)> body_;
};

}  // namespace

void register_box2d_mountain_car() {
  EnvironmentEntry e = model_entry<MountainCarRules, Box2DMountainCarDynamics>(
      "mountain_car", "the same car sliding on a hill simulated by Box2D 2.4.1");
  e.sample_cost = 20;  // an engine step costs about 20 analytic ones (the scheduler's estimate)
  e.make_batch = [](const Environment& prototype, int capacity,
                    const BatchOptions& options) -> std::unique_ptr<BatchEnvironment> {
    const auto* car = dynamic_cast<const Box2DMountainCar*>(&prototype);
    if (!car) return nullptr;
    return std::make_unique<Box2DMountainCarBatch>(car->params(), car->spec(), capacity, options.threads);
  };
  register_environment_beside_its_id(std::move(e));
}

}  // namespace cipg
