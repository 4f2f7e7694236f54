#include "envs/box2d/mountain_car.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <box2d/box2d.h>

#include "core/error.h"
#include "core/interrupt.h"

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

class Box2DMountainCarDynamics::World {
 public:
  explicit World(const Box2DMountainCarParams& p);

  /// Replaces the car by a new one at model position x with horizontal velocity u (m/s) along the hill.
  void place(double x, double u);
  struct Outcome {
    double centre_x = 0;        // m: the car's centre after the step
    bool hit_wall = false;      // the car touched the wall during the step
    bool against_wall = false;  // ... and still touched it in the last Box2D step
  };
  /// One control step under thrust a in {-1, 0, 1}.
  Outcome step(double a);
  /// The car's centre X (m).
  double centre_x() const { return static_cast<double>(car_->GetPosition().x); }

  Hill hill;
  double tau;        // s per control step
  double h;          // s per Box2D step
  double speed_cap;  // m/s: governor on the horizontal speed
  long airborne_substeps = 0;

 private:
  struct Contact {
    bool hill = false, wall = false;
  };
  /// What the car touches.
  Contact contact() const;
  /// Scales the velocity down so that the horizontal speed stays within speed_cap.
  void govern();
  /// hill_shape = tangent: lays the hill's edge tangent to the surface under the car for the next Box2D step.
  void lay_tangent();

  const Box2DMountainCarParams& p_;
  bool impulse_;  // thrust_mode == "impulse"
  b2World world_;
  b2Body* terrain_ = nullptr;
  b2Body* wall_ = nullptr;
  b2Body* car_ = nullptr;
  b2Fixture* tangent_ = nullptr;  // hill_shape = tangent: the one edge of the hill
  double contact_distance_;       // m: centre-to-terrain distance of the resting car
  double tangent_reach_;          // m: half-length of the tangent edge
};

Box2DMountainCarDynamics::World::World(const Box2DMountainCarParams& p)
    : hill{p.metres_per_unit, p.hill_amplitude, p.hill_frequency},
      tau(p.seconds_per_step()),
      h(tau / p.substeps),
      speed_cap(p.max_speed * p.metres_per_unit / tau),
      p_(p),
      impulse_(p.thrust_mode == "impulse"),
      world_(b2Vec2(0.0f, static_cast<float>(-p.gravity))),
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

  // Terrain: the inner parallel curve, at contact_distance_, of the centre's path Y = s A sin(f X / s),
  // so that a circle resting on it has its centre on the path; solid below (one-sided edges, vertices
  // right to left). Either one edge tangent to that curve under the car, re-laid by lay_tangent()
  // before every Box2D step, or a chain of n edges reaching 0.1 units beyond the goal and the wall.
  b2BodyDef ground;
  terrain_ = world_.CreateBody(&ground);
  b2FixtureDef terrain_fixture;
  terrain_fixture.friction = 0.0f;
  terrain_fixture.restitution = 0.0f;
  if (p.hill_shape == "tangent") {
    b2EdgeShape edge;  // any edge: lay_tangent() places it before the first step
    edge.SetOneSided(b2Vec2(1, 0), b2Vec2(0, 0), b2Vec2(-1, 0), b2Vec2(-2, 0));
    terrain_fixture.shape = &edge;
    tangent_ = terrain_->CreateFixture(&terrain_fixture);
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
    terrain_->CreateFixture(&terrain_fixture);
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

  place(-0.5, 0.0);
}

void Box2DMountainCarDynamics::World::place(double x, double u) {
  // A new body has no contacts and hence no warm-start impulses: the step after set_state does not
  // depend on what happened before it.
  if (car_) world_.DestroyBody(car_);
  const double X = hill.s * x;
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position.Set(static_cast<float>(X), static_cast<float>(hill.centre_y(X)));
  def.fixedRotation = true;  // a slider, not a wheel: no rolling inertia
  def.allowSleep = false;
  def.linearVelocity.Set(static_cast<float>(u), static_cast<float>(u * hill.slope(X)));
  car_ = world_.CreateBody(&def);
  b2CircleShape circle;
  circle.m_radius = static_cast<float>(p_.car_radius);
  b2FixtureDef fixture;
  fixture.shape = &circle;
  fixture.density = static_cast<float>(1.0 / (3.141592653589793 * p_.car_radius * p_.car_radius));  // about 1 kg
  fixture.friction = 0.0f;
  fixture.restitution = 0.0f;
  car_->CreateFixture(&fixture);
}

void Box2DMountainCarDynamics::World::lay_tangent() {
  // The tangent at the surface point under the path point (X, s A sin(f X / s)): that point is
  // contact_distance_ below it along the normal (-slope, 1) / norm; the edge runs tangent_reach_ to
  // either side, with collinear ghost vertices (no corner for the circle to catch on).
  const double X = centre_x();
  const double slope = hill.slope(X), norm = std::sqrt(1 + slope * slope);
  const double qx = X + contact_distance_ * slope / norm, qy = hill.centre_y(X) - contact_distance_ / norm;
  const double tx = tangent_reach_ / norm, ty = tangent_reach_ * slope / norm;
  auto along = [&](double k) { return b2Vec2(static_cast<float>(qx + k * tx), static_cast<float>(qy + k * ty)); };
  static_cast<b2EdgeShape*>(tangent_->GetShape())->SetOneSided(along(2), along(1), along(-1), along(-2));
  // a static body's broadphase proxies follow a changed shape only when the body is placed again
  terrain_->SetTransform(terrain_->GetPosition(), 0.0f);
}

void Box2DMountainCarDynamics::World::govern() {
  const b2Vec2 v = car_->GetLinearVelocity();
  const double vx = std::fabs(static_cast<double>(v.x));
  if (vx > speed_cap) car_->SetLinearVelocity(static_cast<float>(speed_cap / vx) * v);
}

Box2DMountainCarDynamics::World::Contact Box2DMountainCarDynamics::World::contact() const {
  Contact c;
  for (const b2ContactEdge* e = car_->GetContactList(); e; e = e->next) {
    if (!e->contact->IsTouching()) continue;
    if (e->other == wall_) c.wall = true;
    if (e->other == terrain_) c.hill = true;
  }
  return c;
}

Box2DMountainCarDynamics::World::Outcome Box2DMountainCarDynamics::World::step(double a) {
  // the engine changes the horizontal velocity by thrust_gain units per step, per step
  const double kick = p_.thrust_gain * a * hill.s / tau;  // m/s
  const float mass = car_->GetMass();
  if (impulse_ && a != 0) {
    car_->ApplyLinearImpulseToCenter(b2Vec2(mass * static_cast<float>(kick), 0.0f), true);
    govern();
  }
  const float hf = static_cast<float>(h);
  const b2Vec2 force(mass * static_cast<float>(kick / tau), 0.0f);
  Outcome out;
  for (int i = 0; i < p_.substeps && !substep_interrupted(i); ++i) {
    if (tangent_) lay_tangent();
    if (!impulse_) car_->ApplyForceToCenter(force, true);  // the world clears forces after every Step
    world_.Step(hf, p_.velocity_iterations, p_.position_iterations);
    govern();
    const Contact c = contact();  // touching flags as of this Step's collision pass
    out.hit_wall = out.hit_wall || c.wall;
    out.against_wall = c.wall;
    if (!c.wall && !c.hill) ++airborne_substeps;
  }
  out.centre_x = centre_x();
  return out;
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

}  // namespace

Box2DMountainCarDynamics::Box2DMountainCarDynamics(const Params& p) {
  validate(p);
  world_ = std::make_unique<World>(p);
}

Box2DMountainCarDynamics::~Box2DMountainCarDynamics() = default;

void Box2DMountainCarDynamics::write(const Params& p, const MountainCarState& s) {
  // v is the displacement over a step (a mean velocity); Box2D's semi-implicit Euler stores the
  // velocity half a Box2D step back. Both differ from the velocity at x by half a step of the
  // bead's acceleration (per step^2, from the hill's slope and curvature and gravity):
  //   a = -(g h' + h' h'' v^2) / (1 + h'^2),  g = gravity tau^2 / s,
  // so the car starts with v + (1 - 1/substeps) a / 2 units per step.
  const Hill& hill = world_->hill;
  const double X = hill.s * s.x;
  const double slope = hill.slope(X), curvature = hill.curvature(X) * hill.s;  // per unit
  const double g = p.gravity * world_->tau * world_->tau / hill.s;
  const double accel = -(g * slope + slope * curvature * s.v * s.v) / (1 + slope * slope);
  const double u = s.v + (1.0 - 1.0 / p.substeps) * 0.5 * accel;
  world_->place(s.x, u * hill.s / world_->tau);
}

MountainCarState Box2DMountainCarDynamics::advance(const Params& p, const MountainCarState&, double thrust) {
  const double before = world_->centre_x() / world_->hill.s;
  const World::Outcome out = world_->step(thrust);
  const double after = out.centre_x / world_->hill.s;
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

long Box2DMountainCarDynamics::airborne_substeps() const { return world_->airborne_substeps; }

void register_box2d_mountain_car() {
  EnvironmentEntry e = model_entry<MountainCarRules, Box2DMountainCarDynamics>(
      "mountain_car", "the same car sliding on a hill simulated by Box2D 2.4.1");
  e.sample_cost = 20;  // an engine step costs about 20 analytic ones (the scheduler's estimate)
  register_environment_beside_its_id(std::move(e));
}

}  // namespace cipg
