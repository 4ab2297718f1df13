#include "platform/sim/scenario_suite.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "platform/sim/sim_skeleton_sensor.hpp"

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

// Away from the base, on the floor.
Eigen::Vector2d outward(const Eigen::Vector2d& p_base_m) {
  return p_base_m.norm() > 1e-6 ? Eigen::Vector2d(p_base_m.normalized()) : Eigen::Vector2d::UnitX();
}

// From `to`, a start `range` away within +-60 degrees of `direction`: where a person walks in
// from to stand at `to`.
Eigen::Vector2d start_towards(const Eigen::Vector2d& to, const Eigen::Vector2d& direction,
                              double range_m, Draw& d) {
  const double turn = d.uniform(-M_PI / 3.0, M_PI / 3.0);
  return to + range_m * (Eigen::Rotation2Dd(turn) * direction);
}

double leg_time_s(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double speed_mps) {
  return (to - from).norm() / speed_mps;
}

// The random walker (the suite's scenarios before the situations): from `start`, towards the
// floor around the robot, a second leg at another speed, back; sometimes a reach.
ScriptedHumanSpec random_walker(Cell& c, Draw& d, const Eigen::Vector2d& start, double enter_s) {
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
  return h;
}

ScriptedHumanSpec random_approach(Cell& c, Draw& d) {
  const Eigen::Vector2d start = far_point_in_view(c, d);
  return random_walker(c, d, start, d.uniform(0.0, 4.0));
}

// One of the pair: from beyond the path's end on `side` (+1, -1 along its axis) up to just
// past that end, at `speed`; stands, and goes back.
ScriptedHumanSpec from_path_end(Cell& c, Draw& d, double side, double speed_mps,
                                double start_range_m) {
  const Eigen::Vector2d normal(-c.path.axis.y(), c.path.axis.x());
  const Eigen::Vector2d end = c.path.centre + side * c.path.half_length_m * c.path.axis;
  const Eigen::Vector2d to = end + side * d.uniform(0.15, 0.35) * c.path.axis;
  ScriptedHumanSpec h = c.new_person();
  h.start_base_m = to + side * start_range_m * c.path.axis + d.uniform(-0.6, 0.6) * normal;
  h.enter_s = d.uniform(0.0, 3.0);
  h.waypoints.push_back({to, speed_mps, d.uniform(1.0, 4.0)});
  h.waypoints.push_back({h.start_base_m, 1.0, 0.0});
  return h;
}

void opposite_sides(Cell& c, Draw& d, std::vector<ScriptedHumanSpec>& people) {
  const double v_danger = c.config.safety.v_h_danger_mps;
  const double fast = d.uniform(std::max(3.0 * v_danger, 0.8), c.options.max_speed_mps);
  const double slow = d.uniform(0.5, 0.9) * v_danger;
  const double fast_side = d.chance(0.5) ? 1.0 : -1.0;
  people.push_back(from_path_end(c, d, fast_side, fast, d.uniform(1.5, 2.5)));
  people.push_back(from_path_end(c, d, -fast_side, slow, d.uniform(0.6, 1.0)));
}

// Walks in from the front of the path to `to`, the last half metre slowly; the walk's arrival
// time is returned.
double walk_up_to(ScriptedHumanSpec& h, const Eigen::Vector2d& to, Draw& d) {
  h.start_base_m = start_towards(to, outward(to), d.uniform(1.5, 2.5), d);
  h.enter_s = d.uniform(0.0, 2.0);
  const Eigen::Vector2d mid = to + 0.5 * (h.start_base_m - to).normalized();
  const double v_in = d.uniform(0.4, 1.0), v_last = d.uniform(0.1, 0.4);
  h.waypoints.push_back({mid, v_in, 0.0});
  h.waypoints.push_back({to, v_last, 0.0});
  return h.enter_s + leg_time_s(h.start_base_m, mid, v_in) + leg_time_s(mid, to, v_last);
}

ScriptedHumanSpec stand_on_path(Cell& c, Draw& d, double& duration_s) {
  const Eigen::Vector2d p = point_on_path(c, d).head<2>();
  // On the path: his body over its edge (the torso's front within the rules' impede distance).
  const Eigen::Vector2d to = p + d.uniform(0.2, 0.3) * outward(p);
  ScriptedHumanSpec h = c.new_person();
  const double arrive_s = walk_up_to(h, to, d);
  h.waypoints.back().pause_s = kStandOnPathS;
  h.waypoints.push_back({h.start_base_m, 1.0, 0.0});
  const double gone_s = arrive_s + kStandOnPathS + leg_time_s(to, h.start_base_m, 1.0);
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

ScriptedHumanSpec reach_at_tool(Cell& c, Draw& d) {
  const Eigen::Vector3d tool = point_on_path(c, d);
  const Eigen::Vector2d p = tool.head<2>();
  const Eigen::Vector2d to = p + d.uniform(0.35, 0.5) * outward(p);
  ScriptedHumanSpec h = c.new_person();
  double t = walk_up_to(h, to, d) + 0.5;
  h.waypoints.back().pause_s = 1e3;  // stays beside the path
  while (t < c.options.duration_s - 1.5) {
    HumanReach r{t, 1.0, tool, d.chance(0.5)};
    r.duration_s = reach_duration_s(h, r, d.uniform(kReachHandMinMps, kReachHandMaxMps));
    h.reaches.push_back(r);
    t += r.duration_s + d.uniform(1.0, 3.0);
  }
  return h;
}

ScriptedHumanSpec walk_at_base(Cell& c, Draw& d) {
  ScriptedHumanSpec h = c.new_person();
  // From the far side of the view, 2-3 m out: the Kinect's 4 m range sees the last 1.3 m or so.
  h.start_base_m = d.uniform(2.0, 3.0) * outward(far_point_in_view(c, d));
  h.enter_s = d.uniform(0.0, 3.0);
  const Eigen::Vector2d stop = d.uniform(0.35, 0.6) * outward(h.start_base_m);
  h.waypoints.push_back({stop, kBaseWalkerSpeedMps, d.uniform(1.0, 3.0)});
  h.waypoints.push_back({h.start_base_m, 1.0, 0.0});
  return h;
}

// The floor distance from a point to a segment.
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double n2 = ab.squaredNorm();
  const double t = n2 > 1e-12 ? std::clamp((p - a).dot(ab) / n2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// To and fro on a line from the path towards the far side of the view, between a point by the
// path and one half a metre or more further off, every leg at v_H_danger +- 10 %, until the run
// ends. The line never comes nearer the base than the path does (he hovers by the path, not
// between it and the robot, nor through the robot's base): redrawn until it keeps clear.
ScriptedHumanSpec hover_at_danger(Cell& c, Draw& d) {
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
  for (int leg = 0; t < c.options.duration_s; ++leg) {
    const double v = v_danger * d.uniform(1.0 - kHoverBand, 1.0 + kHoverBand);
    h.waypoints.push_back({leg % 2 == 0 ? near : far, v, 0.0});
    t += leg_time_s(near, far, v);
  }
  return h;
}

// In view at the first frame, and not standing in the robot: at least as far from the base as
// the path is (the view's range band holds the base itself), redrawn until so.
ScriptedHumanSpec in_view_at_start(Cell& c, Draw& d) {
  const double clearance = floor_distance_to_path(c.config, Eigen::Vector2d::Zero());
  Eigen::Vector2d start;
  for (int attempt = 0; attempt < 64; ++attempt) {
    start =
        floor_point_in_view(c.config, d.uniform(2.4, 3.6), d.uniform(-20.0, 20.0) * M_PI / 180.0);
    if (start.norm() >= clearance) break;
  }
  return random_walker(c, d, start, 0.0);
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

Situation suite_situation(std::uint64_t seed, int index, const SuiteOptions& options) {
  if (options.only) return *options.only;
  const auto k = static_cast<std::uint64_t>(index);
  const auto n = static_cast<std::uint64_t>(situations_in_block(options));
  return block_order(seed, k / n, options)[k % n];
}

Scenario random_scenario(const Config& config, std::uint64_t seed, int index,
                         const SuiteOptions& options) {
  Draw d(seed * 1000003ull + static_cast<std::uint64_t>(index));
  Cell cell{config, options, path_footprint(config), seed, index};
  const Situation situation = suite_situation(seed, index, options);
  Scenario s;
  s.name = "suite " + std::to_string(seed) + "/" + std::to_string(index);
  s.file = "suite:" + std::to_string(seed) + ":" + std::to_string(index);
  s.situation = to_string(situation);
  s.seed = seed * 7919ull + static_cast<std::uint64_t>(index) + 1;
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
