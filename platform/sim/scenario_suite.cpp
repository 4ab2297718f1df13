#include "platform/sim/scenario_suite.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "firmware/robot/capsules.hpp"
#include "firmware/robot/ik.hpp"
#include "firmware/robot/kinematics.hpp"
#include "firmware/robot/path_check.hpp"
#include "firmware/safety/human_robot_geometry.hpp"
#include "firmware/safety/separation_guard.hpp"
#include "platform/sim/human/truth_body.hpp"
#include "platform/sim/sim_skeleton_sensor.hpp"
#include "platform/sim/truth_arm.hpp"

namespace aca::sim {
namespace {

constexpr double kHalfFovDrawRad = 24.0 * M_PI / 180.0;  // inside the 28.5 degree half angle

constexpr std::array<FaultKind, 14> kFaultKinds = {
    FaultKind::kSensorDropout,      FaultKind::kFrozenFrames,  FaultKind::kNanJoint,
    FaultKind::kDriveFault,         FaultKind::kHeartbeatLoss, FaultKind::kBusOff,
    FaultKind::kDriveRefusesEnable, FaultKind::kBlankFrames,   FaultKind::kEstopPressed,
    FaultKind::kEnablingReleased,   FaultKind::kRelaySilent,   FaultKind::kOverrunBurst,
    FaultKind::kPerceptionHang,     FaultKind::kMasterKilled};

// The run's random stream: uniform draws from (seed, k).
class Draw {
 public:
  explicit Draw(std::uint64_t key) : rng_(key) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }

 private:
  std::mt19937_64 rng_;
};

// Where the situations put people: the camera, the path, the rules' threshold, the run's time.
struct Cell {
  const Config& config;
  const SuiteOptions& options;
  PathFootprint path;
  std::uint64_t seed = 0;
  int index = 0;
  int people = 0;
  const WalkInRule* rule = nullptr;
  std::uint64_t scenario_seed = 0;  // the girths are drawn from it (sim_world)

  // A person's spec with his stature, from a stream of its own per person (the rest of the
  // scenario is what it was without it); the girth is drawn by the cell from the run's seed.
  ScriptedHumanSpec new_person() {
    std::mt19937_64 stature(seed * 2654435761ull + static_cast<std::uint64_t>(index) * 31 +
                            static_cast<std::uint64_t>(people++));
    ScriptedHumanSpec h;
    h.height_m = std::uniform_real_distribution<double>(1.5, 2.0)(stature);
    return h;
  }
};

// A floor point seen by the camera at the given range (m) and bearing (rad, 0 = optical axis).
Eigen::Vector2d floor_point_in_view(const Config& config, double range_m, double bearing_rad) {
  const Eigen::Isometry3d base_from_cam = base_from_kinect(config.camera.mount);
  const Eigen::Vector3d axis = base_from_cam.linear().col(2);
  const Eigen::Vector2d forward = axis.head<2>().normalized();
  const Eigen::Vector2d dir = Eigen::Rotation2Dd(bearing_rad) * forward;
  return base_from_cam.translation().head<2>() + range_m * dir;
}

Eigen::Vector2d far_point_in_view(Cell& c, Draw& d) {
  return floor_point_in_view(c.config, d.uniform(3.0, 3.8),
                             d.uniform(-kHalfFovDrawRad, kHalfFovDrawRad));
}

// A point of the working path (a waypoint polygon's edge), base frame.
Eigen::Vector3d point_on_path(Cell& c, Draw& d) {
  const PathConfig& path = c.config.robot.path;
  const int n = std::max(path.count, 1);
  const int i = std::min(static_cast<int>(d.uniform(0.0, n)), n - 1);
  const double t = d.uniform(0.0, 1.0);
  const auto& a = path.p_base_m[static_cast<std::size_t>(i)];
  const auto& b = path.p_base_m[static_cast<std::size_t>((i + 1) % n)];
  return a + t * (b - a);
}

// The floor distance from a point to a segment.
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double n2 = ab.squaredNorm();
  const double t = n2 > 1e-12 ? std::clamp((p - a).dot(ab) / n2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Away from the base, on the floor.
Eigen::Vector2d outward(const Eigen::Vector2d& p_base_m) {
  return p_base_m.norm() > 1e-6 ? Eigen::Vector2d(p_base_m.normalized()) : Eigen::Vector2d::UnitX();
}

// From `to`, a start `range` away within +-60 degrees of `direction`: where a person walks in
// from to stand at `to`.
Eigen::Vector2d start_towards(const Eigen::Vector2d& to, const Eigen::Vector2d& direction,
                              double range_m, Draw& d, double max_turn_rad = M_PI / 3.0) {
  const double turn = d.uniform(-max_turn_rad, max_turn_rad);
  return to + range_m * (Eigen::Rotation2Dd(turn) * direction);
}

double leg_time_s(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double speed_mps) {
  return (to - from).norm() / speed_mps;
}

WalkInCheck check_spec(const Config& config, const WalkInRule& rule, const ScriptedHumanSpec& spec,
                       double girth, double duration_s, bool in_view);

constexpr double kWalkInStepM = 0.2;
constexpr double kRandomWalkInMps = 0.5;  // a random walker walks in at least this fast
constexpr double kMaxWalkInM = 6.0;

// Walking in (docs/suites.md): the person's start moved back along his first leg (away from where
// it goes) until he appears unseen or at the fence, far enough from the arm's path, and is first
// seen far enough from it; he walks in along the leg at its speed. He is at his old start when
// the script had him appear there, or, when the walk-in would begin before t = 0, everything he
// does comes that much later (returned: the delay). A first leg slower than min_speed_mps gets
// a walk-in leg of its own at that speed (a random walker's first leg may be 0.05 m/s). A script no
// walk-in can mend (a leg near the Kinect, a leg that enters the view near the arm) is left as it
// was: the rule's test names it.
double walk_in(Cell& c, ScriptedHumanSpec& h, double min_speed_mps = 0.0) {
  const double girth = draw_girth(c.scenario_seed, c.people - 1);
  const double horizon_s = c.options.duration_s + 10.0;
  if (check_spec(c.config, *c.rule, h, girth, horizon_s, false).ok) return 0.0;
  const Eigen::Vector2d to = h.waypoints.empty() ? h.start_base_m : h.waypoints[0].to_base_m;
  const Eigen::Vector2d back = h.start_base_m - to;
  const Eigen::Vector2d u =
      back.norm() > 1e-6 ? Eigen::Vector2d(back.normalized()) : outward(h.start_base_m);
  const double leg_mps = h.waypoints.empty() ? 1.0 : h.waypoints[0].speed_mps;
  const bool own_leg = leg_mps < min_speed_mps;
  const double v = own_leg ? min_speed_mps : leg_mps;
  for (double lambda = kWalkInStepM; lambda <= kMaxWalkInM; lambda += kWalkInStepM) {
    ScriptedHumanSpec t = h;
    t.start_base_m = h.start_base_m + lambda * u;
    if (own_leg) t.waypoints.insert(t.waypoints.begin(), HumanWaypoint{h.start_base_m, v, 0.0});
    const double walk_s = lambda / v;
    const double delay_s = std::max(0.0, walk_s - h.enter_s);
    t.enter_s = h.enter_s + delay_s - walk_s;
    if (t.leave_s >= 0.0) t.leave_s += delay_s;
    for (HumanReach& r : t.reaches) r.start_s += delay_s;
    if (check_spec(c.config, *c.rule, t, girth, horizon_s + delay_s, false).ok) {
      h = std::move(t);
      return delay_s;
    }
  }
  return 0.0;
}

constexpr int kWalkInAttempts = 64;

bool walks_in(Cell& c, const ScriptedHumanSpec& h) {
  return check_spec(c.config, *c.rule, h, draw_girth(c.scenario_seed, c.people - 1),
                    c.options.duration_s + 10.0, false)
      .ok;
}

// The person `build` draws, redrawn until he walks in (at most kWalkInAttempts times). Moving the
// start back mends most scripts; what it cannot mend is a walk that enters the camera's view
// near the arm (this cell's Kinect sees the path from one side: who comes from the other is
// first seen within a few tenths of a metre of the arm) or one past the Kinect itself.
template <typename Build>
ScriptedHumanSpec until_walks_in(Cell& c, Build build) {
  const int person = c.people;
  ScriptedHumanSpec h;
  for (int attempt = 0; attempt < kWalkInAttempts; ++attempt) {
    c.people = person;
    h = build();
    if (walks_in(c, h)) break;
  }
  return h;
}

// The random walker (the suite's scenarios before the situations): from `start`, towards the
// floor around the robot, a second leg at another speed, back; sometimes a reach.
ScriptedHumanSpec random_walker(Cell& c, Draw& d, const Eigen::Vector2d& start, double enter_s,
                                bool walks_in = true) {
  const double v_max = c.options.max_speed_mps;
  ScriptedHumanSpec h = c.new_person();
  h.start_base_m = start;
  h.enter_s = enter_s;
  // Towards the arm: the camera looks across the base (2.6 m away), so this band of range and
  // bearing is the floor around the robot, within about 1.2 m of its base.
  const Eigen::Vector2d near = floor_point_in_view(c.config, d.uniform(1.6, 2.8),
                                                   d.uniform(-kHalfFovDrawRad, kHalfFovDrawRad));
  const double approach = d.uniform(0.0, v_max);
  const Eigen::Vector2d mid = start + d.uniform(0.3, 0.7) * (near - start);
  h.waypoints.push_back({mid, std::max(approach, 0.05), d.uniform(0.0, 1.0)});
  // A second leg at another speed: a sudden acceleration or a slow-down.
  h.waypoints.push_back({near, std::max(d.uniform(0.0, v_max), 0.05), d.uniform(0.0, 4.0)});
  h.waypoints.push_back({start, std::max(d.uniform(0.3, v_max), 0.05), 0.0});
  if (d.chance(0.3)) {
    const double end = c.options.duration_s;
    h.reaches.push_back(
        {d.uniform(2.0, end - 2.0), d.uniform(1.0, 2.5),
         Eigen::Vector3d(d.uniform(0.4, 0.8), d.uniform(-0.4, 0.4), d.uniform(0.4, 1.2)),
         d.chance(0.5)});
  }
  if (walks_in) walk_in(c, h, kRandomWalkInMps);
  return h;
}

ScriptedHumanSpec random_approach(Cell& c, Draw& d) {
  return until_walks_in(c, [&] {
    const Eigen::Vector2d start = far_point_in_view(c, d);
    return random_walker(c, d, start, d.uniform(0.0, 4.0));
  });
}

// A start drawn by `draw`, redrawn until the straight leg from it to `to` keeps clear of the
// Kinect (at most kWalkInAttempts draws; the last one stands, and the walk-in rule judges it).
template <typename DrawStart>
Eigen::Vector2d start_clear_of_camera(const Cell& c, const Eigen::Vector2d& to, DrawStart draw) {
  Eigen::Vector2d start = draw();
  for (int attempt = 1; attempt < kWalkInAttempts; ++attempt) {
    if (segment_distance(c.rule->camera_floor_m, start, to) >= kCameraClearanceM) break;
    start = draw();
  }
  return start;
}

// One of the pair: from beyond the path's end on `side` (+1, -1 along its axis) up to just
// past that end, at `speed`; stands, and goes back.
ScriptedHumanSpec from_path_end(Cell& c, Draw& d, double side, double speed_mps,
                                double start_range_m) {
  const Eigen::Vector2d normal(-c.path.axis.y(), c.path.axis.x());
  const Eigen::Vector2d end = c.path.centre + side * c.path.half_length_m * c.path.axis;
  const Eigen::Vector2d to = end + side * d.uniform(0.15, 0.35) * c.path.axis;
  ScriptedHumanSpec h = c.new_person();
  // Off the Kinect (it stands by one end of the path).
  h.start_base_m = start_clear_of_camera(c, to, [&] {
    return Eigen::Vector2d(to + side * start_range_m * c.path.axis + d.uniform(-0.6, 0.6) * normal);
  });
  h.enter_s = d.uniform(0.0, 3.0);
  h.waypoints.push_back({to, speed_mps, d.uniform(1.0, 4.0)});
  h.waypoints.push_back({h.start_base_m, 1.0, 0.0});
  walk_in(c, h);
  return h;
}

void opposite_sides(Cell& c, Draw& d, std::vector<ScriptedHumanSpec>& people) {
  const double v_danger = c.config.safety.v_h_danger_mps;
  const double fast = d.uniform(std::max(3.0 * v_danger, 0.8), c.options.max_speed_mps);
  const double slow = d.uniform(0.5, 0.9) * v_danger;
  const double fast_side = d.chance(0.5) ? 1.0 : -1.0;
  people.push_back(
      until_walks_in(c, [&] { return from_path_end(c, d, fast_side, fast, d.uniform(1.5, 2.5)); }));
  people.push_back(until_walks_in(
      c, [&] { return from_path_end(c, d, -fast_side, slow, d.uniform(0.6, 1.0)); }));
}

// Walks in from the front of the path to `to`, the last half metre slowly; the walk's arrival
// time is returned.
double walk_up_to(Cell& c, ScriptedHumanSpec& h, const Eigen::Vector2d& to, Draw& d) {
  // Not through the Kinect (a walk from the front of the path passes it).
  h.start_base_m = start_clear_of_camera(
      c, to, [&] { return start_towards(to, outward(to), d.uniform(1.5, 2.5), d, M_PI / 2.0); });
  h.enter_s = d.uniform(0.0, 2.0);
  const Eigen::Vector2d mid = to + 0.5 * (h.start_base_m - to).normalized();
  const double v_in = d.uniform(0.4, 1.0), v_last = d.uniform(0.1, 0.4);
  h.waypoints.push_back({mid, v_in, 0.0});
  h.waypoints.push_back({to, v_last, 0.0});
  return h.enter_s + leg_time_s(h.start_base_m, mid, v_in) + leg_time_s(mid, to, v_last);
}

ScriptedHumanSpec stand_on_path_once(Cell& c, Draw& d, double& duration_s) {
  const Eigen::Vector2d p = point_on_path(c, d).head<2>();
  // On the path: his body over its edge (the torso's front within the rules' impede distance).
  const Eigen::Vector2d to = p + d.uniform(0.2, 0.3) * outward(p);
  ScriptedHumanSpec h = c.new_person();
  const double arrive_s = walk_up_to(c, h, to, d);
  h.waypoints.back().pause_s = kStandOnPathS;
  h.waypoints.push_back({h.start_base_m, 1.0, 0.0});
  const double leave_s = leg_time_s(to, h.start_base_m, 1.0);
  const double gone_s = arrive_s + walk_in(c, h) + kStandOnPathS + leave_s;
  duration_s = std::max(duration_s, std::ceil(gone_s + 1.0));
  return h;
}

// The reach's duration for a peak hand speed: the hand goes out along a smoothstep over a
// third of the reach (peak rate 1.5 / (duration / 3)), from where it hangs to where it holds.
double reach_duration_s(const ScriptedHumanSpec& h, HumanReach reach, double hand_mps) {
  const int wrist = index(reach.right_arm ? Joint::kRightWrist : Joint::kLeftWrist);
  reach.duration_s = 1.0;
  ScriptedHumanSpec probe = h;
  probe.reaches = {reach};
  const ScriptedHuman person(probe);
  const auto hold = person.at(reach.start_s + 0.5).joint_base_m[static_cast<std::size_t>(wrist)];
  const auto rest = person.at(reach.start_s).joint_base_m[static_cast<std::size_t>(wrist)];
  return std::clamp(4.5 * (hold - rest).norm() / hand_mps, 0.1, 60.0);
}

ScriptedHumanSpec reach_at_tool_once(Cell& c, Draw& d) {
  const Eigen::Vector3d tool = point_on_path(c, d);
  const Eigen::Vector2d p = tool.head<2>();
  const Eigen::Vector2d to = p + d.uniform(0.35, 0.5) * outward(p);
  ScriptedHumanSpec h = c.new_person();
  double t = walk_up_to(c, h, to, d) + 0.5;
  h.waypoints.back().pause_s = 1e3;  // stays beside the path
  while (t < c.options.duration_s - 1.5) {
    HumanReach r{t, 1.0, tool, d.chance(0.5)};
    r.duration_s = reach_duration_s(h, r, d.uniform(kReachHandMinMps, kReachHandMaxMps));
    h.reaches.push_back(r);
    t += r.duration_s + d.uniform(1.0, 3.0);
  }
  walk_in(c, h);
  return h;
}

ScriptedHumanSpec walk_at_base_once(Cell& c, Draw& d);
ScriptedHumanSpec hover_at_danger_once(Cell& c, Draw& d);

ScriptedHumanSpec stand_on_path(Cell& c, Draw& d, double& duration_s) {
  double wanted_s = duration_s;
  ScriptedHumanSpec h = until_walks_in(c, [&] {
    wanted_s = duration_s;
    return stand_on_path_once(c, d, wanted_s);
  });
  duration_s = wanted_s;
  return h;
}

ScriptedHumanSpec reach_at_tool(Cell& c, Draw& d) {
  return until_walks_in(c, [&] { return reach_at_tool_once(c, d); });
}

ScriptedHumanSpec walk_at_base(Cell& c, Draw& d) {
  return until_walks_in(c, [&] { return walk_at_base_once(c, d); });
}

ScriptedHumanSpec hover_at_danger(Cell& c, Draw& d) {
  return until_walks_in(c, [&] { return hover_at_danger_once(c, d); });
}

ScriptedHumanSpec walk_at_base_once(Cell& c, Draw& d) {
  ScriptedHumanSpec h = c.new_person();
  // From the far side of the view, 2-3 m out: the Kinect's 4 m range sees the last 1.3 m or so.
  h.start_base_m = d.uniform(2.0, 3.0) * outward(far_point_in_view(c, d));
  h.enter_s = d.uniform(0.0, 3.0);
  const Eigen::Vector2d stop = d.uniform(0.35, 0.6) * outward(h.start_base_m);
  h.waypoints.push_back({stop, kBaseWalkerSpeedMps, d.uniform(1.0, 3.0)});
  h.waypoints.push_back({h.start_base_m, 1.0, 0.0});
  walk_in(c, h);
  return h;
}

// To and fro on a line from the path towards the far side of the view, between a point by the
// path and one half a metre or more further off, every leg at v_H_danger +- 10 %, until the run
// ends. The line never comes nearer the base than the path does (he hovers by the path, not
// between it and the robot, nor through the robot's base): redrawn until it keeps clear.
ScriptedHumanSpec hover_at_danger_once(Cell& c, Draw& d) {
  const double v_danger = c.config.safety.v_h_danger_mps;
  const double clearance = floor_distance_to_path(c.config, Eigen::Vector2d::Zero());
  Eigen::Vector2d near, far;
  for (int attempt = 0; attempt < 64; ++attempt) {
    const Eigen::Vector2d p = point_on_path(c, d).head<2>();
    const Eigen::Vector2d dir = (far_point_in_view(c, d) - p).normalized();
    near = p + d.uniform(0.35, 0.5) * dir;
    far = near + d.uniform(0.5, 0.8) * dir;
    if (segment_distance(Eigen::Vector2d::Zero(), near, far) >= clearance) break;
  }
  ScriptedHumanSpec h = c.new_person();
  h.start_base_m = far;
  h.enter_s = d.uniform(0.0, 2.0);
  double t = h.enter_s;
  // Legs past the run's end: the walk-in may delay the hover by some seconds.
  for (int leg = 0; t < c.options.duration_s + 10.0; ++leg) {
    const double v = v_danger * d.uniform(1.0 - kHoverBand, 1.0 + kHoverBand);
    h.waypoints.push_back({leg % 2 == 0 ? near : far, v, 0.0});
    t += leg_time_s(near, far, v);
  }
  walk_in(c, h);
  return h;
}

// In view at the first frame, and not standing in the robot: at least as far from the base as
// the path is (the view's range band holds the base itself), and outside the protective
// separation of the arm at rest (the walk-in rule's at_start_m: the arm has not moved yet),
// redrawn until so. He walks as a random walker from there, seen all the way.
ScriptedHumanSpec in_view_at_start(Cell& c, Draw& d) {
  const double clearance = floor_distance_to_path(c.config, Eigen::Vector2d::Zero());
  const int person = c.people;
  ScriptedHumanSpec h;
  for (int attempt = 0; attempt < 64; ++attempt) {
    c.people = person;
    const Eigen::Vector2d start =
        floor_point_in_view(c.config, d.uniform(2.4, 3.6), d.uniform(-20.0, 20.0) * M_PI / 180.0);
    h = random_walker(c, d, start, 0.0, /*walks_in=*/false);
    if (start.norm() < clearance) continue;
    if (check_spec(c.config, *c.rule, h, draw_girth(c.scenario_seed, person), 0.0, true).ok) break;
  }
  return h;
}

FaultSpec random_fault(Cell& c, Draw& d, FaultKind kind) {
  FaultSpec f;
  f.kind = kind;
  f.start_s = d.uniform(2.0, c.options.duration_s - 2.0);
  f.duration_s = d.uniform(0.2, 1.5);
  const int targets = kind == FaultKind::kNanJoint ? kJointCount : kArmJoints;
  f.target = std::min(static_cast<int>(d.uniform(0.0, targets)), targets - 1);
  return f;
}

// The situations a block holds, in order.
int situations_in_block(const SuiteOptions& options) {
  return options.faults ? kSituationCount : kSituationCount - 1;
}

// The block's order of situations: a shuffle drawn from (seed, block).
std::array<Situation, kSituationCount> block_order(std::uint64_t seed, std::uint64_t block,
                                                   const SuiteOptions& options) {
  std::array<Situation, kSituationCount> order{};
  for (int i = 0; i < kSituationCount; ++i) order[static_cast<std::size_t>(i)] = Situation(i);
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + block * 2654435761ull + 17);
  const int n = situations_in_block(options);
  for (int i = n - 1; i > 0; --i) {
    const int j = static_cast<int>(std::uniform_int_distribution<int>(0, i)(rng));
    std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
  }
  return order;
}

// Which fault the run's fault situation injects: one kind further each time it comes round.
FaultKind fault_kind(std::uint64_t seed, int index, const SuiteOptions& options) {
  const auto round = options.only ? static_cast<std::uint64_t>(index)
                                  : static_cast<std::uint64_t>(index) /
                                        static_cast<std::uint64_t>(situations_in_block(options));
  return kFaultKinds[(round + seed) % kFaultKinds.size()];
}

// The situation's own people (and fault); returns the run's duration.
double add_situation(Cell& c, Draw& d, Situation situation, FaultKind kind, Scenario& s) {
  double duration_s = c.options.duration_s;
  std::vector<ScriptedHumanSpec> people;
  switch (situation) {
    case Situation::kRandomApproach:
      people.push_back(random_approach(c, d));
      break;
    case Situation::kOppositeSides:
      opposite_sides(c, d, people);
      break;
    case Situation::kStandOnPath:
      people.push_back(stand_on_path(c, d, duration_s));
      break;
    case Situation::kReachAtTool:
      people.push_back(reach_at_tool(c, d));
      break;
    case Situation::kWalkAtBase:
      people.push_back(walk_at_base(c, d));
      break;
    case Situation::kHoverAtDanger:
      people.push_back(hover_at_danger(c, d));
      break;
    case Situation::kInViewAtStart:
      people.push_back(in_view_at_start(c, d));
      break;
    case Situation::kFault:
      people.push_back(random_approach(c, d));
      s.faults.push_back(random_fault(c, d, kind));
      break;
  }
  for (ScriptedHumanSpec& h : people) s.scripted_humans.emplace_back(std::move(h));
  return duration_s;
}

}  // namespace

const char* to_string(Situation situation) {
  switch (situation) {
    case Situation::kRandomApproach:
      return "random_approach";
    case Situation::kOppositeSides:
      return "opposite_sides";
    case Situation::kStandOnPath:
      return "stand_on_path";
    case Situation::kReachAtTool:
      return "reach_at_tool";
    case Situation::kWalkAtBase:
      return "walk_at_base";
    case Situation::kHoverAtDanger:
      return "hover_at_danger";
    case Situation::kInViewAtStart:
      return "in_view_at_start";
    case Situation::kFault:
      return "fault";
  }
  return "?";
}

PathFootprint path_footprint(const Config& config) {
  const PathConfig& path = config.robot.path;
  PathFootprint f;
  const int n = std::max(path.count, 1);
  for (int i = 0; i < n; ++i) f.centre += path.p_base_m[static_cast<std::size_t>(i)].head<2>();
  f.centre /= n;
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d e = path.p_base_m[static_cast<std::size_t>(i)].head<2>() - f.centre;
    spread += e * e.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(spread);
  if (eig.eigenvalues()(1) > 1e-12) f.axis = eig.eigenvectors().col(1).normalized();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d e = path.p_base_m[static_cast<std::size_t>(i)].head<2>() - f.centre;
    f.half_length_m = std::max(f.half_length_m, std::abs(e.dot(f.axis)));
  }
  return f;
}

double floor_distance_to_path(const Config& config, const Eigen::Vector2d& p) {
  const PathConfig& path = config.robot.path;
  const int n = std::max(path.count, 1);
  double best = 1e9;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d a = path.p_base_m[static_cast<std::size_t>(i)].head<2>();
    const Eigen::Vector2d b = path.p_base_m[static_cast<std::size_t>((i + 1) % n)].head<2>();
    best = std::min(best, segment_distance(p, a, b));
  }
  return best;
}

int joints_in_view(const Config& config, const HumanTruth& truth) {
  const Eigen::Isometry3d kinect_from_base = base_from_kinect(config.camera.mount).inverse();
  int seen = 0;
  for (const Eigen::Vector3d& p : truth.joint_base_m) seen += in_kinect_view(kinect_from_base * p);
  return seen;
}

WalkInRule walk_in_rule(const Config& config) {
  WalkInRule rule;
  // One lap of the working path as the loop drives it with nobody near: the boot's fitted time
  // law, the CLIK at the control period.
  const RobotModel model(config.robot);
  const RobotModel truth(truth_arm_config(config.robot));
  WorkingPath path(config.robot.path);
  const double dt = to_seconds(config.loop.period_ns);
  const PathCheck fit = fit_path_to_limits(model, path, config.robot.home_q_rad, dt);
  const SafetyConfig safety = safety_config(config);
  JointVector q = fit.q_start;
  PathState state;
  ArmCapsules before, after, true_arm;
  const int lap = static_cast<int>(std::ceil(path.cycle_time_s() / dt)) + 1;
  for (int k = 0; k <= lap; ++k) {
    if (k % 20 == 0) {
      const int n = arm_capsules(truth, q, true_arm);
      rule.arm.insert(rule.arm.end(), true_arm.begin(), true_arm.begin() + n);
    }
    const IkStepResult r = ik_step(model, q, path.target(state), dt);
    const int n = arm_capsules(model, q, before);
    arm_capsules(model, r.q_next_rad, after);
    for (int c = 0; c < n; ++c) {
      const auto i = static_cast<std::size_t>(c);
      const double v = std::max((after[i].a_base_m - before[i].a_base_m).norm(),
                                (after[i].b_base_m - before[i].b_base_m).norm()) /
                       dt;
      rule.arm_speed_mps = std::max(rule.arm_speed_mps, v);
    }
    rule.arm_stop_s =
        std::max(rule.arm_stop_s, stopping_time_s(safety.separation.stop_decel_radps2, r.qd_radps));
    q = r.q_next_rad;
    path.advance(state, dt, r.velocity_scale);
  }
  const SeparationConfig& sep = safety.separation;
  const double k_mps = sep.human_speed_mps;
  const double sampling_m = k_mps * to_seconds(SimSkeletonSensor::kFramePeriod);
  const double d_hr_min = config.safety.d_hr_min_m;
  rule.entry_m =
      d_hr_min + sampling_m +
      protective_separation(sep, k_mps, rule.arm_speed_mps, rule.arm_stop_s, sep.z_d_min_m).total_m;
  rule.at_start_m =
      d_hr_min + sampling_m + protective_separation(sep, k_mps, 0.0, 0.0, sep.z_d_min_m).total_m;
  rule.camera_floor_m = config.camera.mount.position_base_m.head<2>();
  Eigen::Vector3d lo = rule.arm.front().a_base_m, hi = lo;
  for (const Capsule& c : rule.arm) {
    lo = lo.cwiseMin(c.a_base_m).cwiseMin(c.b_base_m);
    hi = hi.cwiseMax(c.a_base_m).cwiseMax(c.b_base_m);
  }
  rule.arm_centre_m = (lo + hi) / 2.0;
  for (const Capsule& c : rule.arm) {
    const double far =
        std::max((c.a_base_m - rule.arm_centre_m).norm(), (c.b_base_m - rule.arm_centre_m).norm());
    rule.arm_radius_m = std::max(rule.arm_radius_m, far + c.radius_m);
  }
  return rule;
}

double separation_to_arm_path(const WalkInRule& rule, const HumanTruth& truth) {
  if (!truth.present) return std::numeric_limits<double>::infinity();
  TruthBody body;
  truth_body(truth, body);
  // Far from the arm's bounding sphere: that lower bound is all the rule needs (it reads beyond
  // any of its distances), and it spares a thousand capsule pairs.
  double bound = std::numeric_limits<double>::infinity();
  for (const Capsule& part : body) {
    const double half = (part.a_base_m - part.b_base_m).norm() / 2.0;
    const double to_mid = ((part.a_base_m + part.b_base_m) / 2.0 - rule.arm_centre_m).norm();
    bound = std::min(bound, to_mid - half - part.radius_m - rule.arm_radius_m);
  }
  if (bound > rule.entry_m + 0.5) return bound;
  double nearest = std::numeric_limits<double>::infinity();
  for (const Capsule& link : rule.arm) {
    for (const Capsule& part : body) {
      const BodyCylinder as_capsule{part.a_base_m, part.b_base_m, part.radius_m};
      nearest = std::min(nearest, capsule_distance(link, as_capsule).distance_m);
    }
  }
  return nearest;
}

bool detectable(const Config& config, const HumanTruth& truth) {
  return truth.present && joints_in_view(config, truth) >= SimSkeletonSensor::kMinVisibleJoints;
}

bool at_fence(const Config& config, const Eigen::Vector2d& p) {
  const Eigen::Vector3d& lo = config.commissioning.cell_min_base_m;
  const Eigen::Vector3d& hi = config.commissioning.cell_max_base_m;
  return p.x() <= lo.x() || p.x() >= hi.x() || p.y() <= lo.y() || p.y() >= hi.y();
}

namespace {

// The rule for one person's script (girth: his build's; duration: the run's).
WalkInCheck check_spec(const Config& config, const WalkInRule& rule, const ScriptedHumanSpec& spec,
                       double girth, double duration_s, bool in_view) {
  WalkInCheck c;
  const ScriptedHuman person(spec);
  const auto at = [&](double t) {
    HumanTruth h = person.at(t);
    h.build = HumanBuild{spec.height_m, girth};
    return h;
  };
  const auto fail = [&](std::string why) {
    c.why = std::move(why);
    c.ok = false;
    return c;
  };
  // Nobody's walk near the Kinect: its legs are straight lines between the script's points.
  Eigen::Vector2d from = spec.start_base_m;
  double camera_m = (from - rule.camera_floor_m).norm();
  for (const HumanWaypoint& w : spec.waypoints) {
    camera_m = std::min(camera_m, segment_distance(rule.camera_floor_m, from, w.to_base_m));
    from = w.to_base_m;
  }
  if (camera_m < kCameraClearanceM)
    return fail("walks " + std::to_string(camera_m) + " m from the Kinect");
  const HumanTruth first = at(spec.enter_s);
  c.appear_m = separation_to_arm_path(rule, first);
  if (in_view) {
    if (c.appear_m < rule.at_start_m)
      return fail("in view at start " + std::to_string(c.appear_m) + " m from the arm's path");
    return c;
  }
  if (c.appear_m < rule.entry_m)
    return fail("appears " + std::to_string(c.appear_m) + " m from the arm's path");
  const Eigen::Vector2d hips =
      first.joint_base_m[static_cast<std::size_t>(index(Joint::kHipCenter))].head<2>();
  if (detectable(config, first) && !at_fence(config, hips))
    return fail("appears in view inside the fence");
  const double frame_s = to_seconds(SimSkeletonSensor::kFramePeriod);
  for (double t = spec.enter_s; t < duration_s; t += frame_s) {
    const HumanTruth h = at(t);
    if (!detectable(config, h)) continue;
    c.seen_s = t;
    c.seen_m = separation_to_arm_path(rule, h);
    if (c.seen_m < rule.entry_m)
      return fail("first seen " + std::to_string(c.seen_m) + " m from the arm's path");
    break;
  }
  return c;
}

}  // namespace

WalkInCheck check_walk_in(const Config& config, const WalkInRule& rule, const Scenario& s,
                          int person, bool in_view) {
  const ScriptedHumanSpec& spec = s.scripted_humans[static_cast<std::size_t>(person)].spec();
  const double girth = spec.girth > 0.0 ? spec.girth : draw_girth(s.seed, person);
  return check_spec(config, rule, spec, girth, s.duration_s, in_view);
}

Situation suite_situation(std::uint64_t seed, int index, const SuiteOptions& options) {
  if (options.only) return *options.only;
  const auto k = static_cast<std::uint64_t>(index);
  const auto n = static_cast<std::uint64_t>(situations_in_block(options));
  return block_order(seed, k / n, options)[k % n];
}

Scenario random_scenario(const Config& config, std::uint64_t seed, int index,
                         const SuiteOptions& options) {
  Draw d(seed * 1000003ull + static_cast<std::uint64_t>(index));
  const WalkInRule rule = walk_in_rule(config);
  Scenario s;
  s.seed = seed * 7919ull + static_cast<std::uint64_t>(index) + 1;
  Cell cell{config, options, path_footprint(config), seed, index, 0, &rule, s.seed};
  const Situation situation = suite_situation(seed, index, options);
  s.name = "suite " + std::to_string(seed) + "/" + std::to_string(index);
  s.file = "suite:" + std::to_string(seed) + ":" + std::to_string(index);
  s.situation = to_string(situation);
  s.duration_s = add_situation(cell, d, situation, fault_kind(seed, index, options), s);
  // Up to two random walkers besides (1 to 3 people in all), from a stream of their own so that
  // the situation's people are the same with or without them.
  Draw extra(seed * 6364136223846793005ull + static_cast<std::uint64_t>(index) * 7 + 3);
  const double u = extra.uniform(0.0, 1.0);
  const int wanted = u < 0.5 ? 0 : u < 0.8 ? 1 : 2;
  const int room = std::max(0, std::min(options.max_people, kMaxSuitePeople) -
                                   static_cast<int>(s.scripted_humans.size()));
  for (int p = 0; p < std::min(wanted, room); ++p) {
    s.scripted_humans.emplace_back(random_approach(cell, extra));
  }
  return s;
}

}  // namespace aca::sim
