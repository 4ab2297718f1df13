// Cost per control cycle of the avoidance chain: geometry (closest pair of 6 capsules x 14
// cylinders), the rule table, the situation assessment, the APF step (case 3 around the body,
// the heaviest mode: 6 x 14 contacts, constraint projection, guard) and the Flacco 2012 step.
// BM_ApfContinue (CLIK through the same guard) is the comparison in the same run.
#include <benchmark/benchmark.h>

#include <array>

#include "firmware/planning/plan.hpp"
#include "firmware/robot/capsules.hpp"
#include "firmware/safety/human_robot_geometry.hpp"
#include "firmware/safety/rule_table.hpp"

namespace aca {
namespace {

const RobotModel& model() {
  static const RobotModel m{RobotConfig{}};
  return m;
}

const JointVector kQ = joint_vector(0.1, 0.5, -0.3, 0.2, 0.8, -0.1);

// A person standing 0.35-0.5 m in front of the flange, walking slowly towards it.
HumanEstimate person() {
  HumanEstimate h;
  h.tracked = true;
  const Eigen::Vector3d hip(1.15, 0.05, 0.25);
  const Eigen::Vector3d offset[kJointCount] = {
      {0, 0, 0.80},     {0, 0, 0.55},     {0, -0.2, 0.52},  {-0.2, -0.23, 0.3}, {-0.4, -0.25, 0.3},
      {0, 0.2, 0.52},   {0, 0.23, 0.24},  {0, 0.25, -0.02}, {0, 0, 0.0},        {0, -0.1, -0.02},
      {0, -0.1, -0.45}, {0, -0.1, -0.88}, {0, 0.1, -0.02},  {0, 0.1, -0.45},    {0, 0.1, -0.88}};
  for (int i = 0; i < kJointCount; ++i) {
    h.joint_base_m[static_cast<std::size_t>(i)] = hip + offset[i];
    h.velocity_base_mps[static_cast<std::size_t>(i)] = Eigen::Vector3d(-0.1, 0, 0);
    h.joint_cov_base_m2[static_cast<std::size_t>(i)] = 1e-4 * Eigen::Matrix3d::Identity();
  }
  body_cylinders(h.joint_base_m, h.cylinders);
  return h;
}

struct Scene {
  HumanEstimate human = person();
  SafetyConfig safety;
  PlanningConfig planning;
  PlanInput in;
  PlannerState state;
  Scene() {
    in.scene.model = &model();
    in.scene.q_rad = kQ;
    in.scene.qd_radps = JointVector::Constant(0.3);
    in.scene.human = &human;
    const Eigen::Vector3d f = flange_pose(model(), kQ).translation();
    in.scene.path_ahead_count = kPathAheadPoints;
    for (int i = 0; i < kPathAheadPoints; ++i) {
      in.scene.path_ahead_base_m[static_cast<std::size_t>(i)] = f + Eigen::Vector3d(0, 0.05 * i, 0);
    }
    in.situation = assess(safety, in.scene);
    in.target.p_base_m = f + Eigen::Vector3d(0, 0.1, 0);
    in.target.r_base = Eigen::Quaterniond(flange_pose(model(), kQ).rotation());
    state.configure(safety, planning);
  }
};

void BM_Geometry(benchmark::State& st) {
  const HumanEstimate h = person();
  ArmCapsules caps;
  const int n = arm_capsules(model(), kQ, caps);
  const auto links = capsule_links(model().config().capsules);
  for (auto _ : st) {
    benchmark::DoNotOptimize(caps);
    HumanRobotPair p = closest_pair(caps, n, links, h.cylinders);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_Geometry);

void BM_RuleEvaluation(benchmark::State& st) {
  RuleEngine rules;
  rules.configure(SafetyConfig{});
  SituationFacts f;
  f.human_present = true;
  f.separation_m = 0.4;
  f.human_speed_mps = 0.1;
  double t = 0.0;
  for (auto _ : st) {
    f.approach_speed_mps = (static_cast<int>(t * 250) % 7) * 0.05;  // walks through the rows
    benchmark::DoNotOptimize(f);
    RuleDecision d = rules.evaluate(f, t);
    benchmark::DoNotOptimize(d);
    t += 0.004;
  }
}
BENCHMARK(BM_RuleEvaluation);

void BM_Assess(benchmark::State& st) {
  Scene s;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.in.scene.q_rad);
    Situation x = assess(s.safety, s.in.scene);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_Assess);

void plan(benchmark::State& st, Strategy strategy, AvoidAction action) {
  Scene s;
  s.in.action = action;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.in.scene.q_rad);
    PlanStep p = plan_step(strategy, s.in, s.state);
    benchmark::DoNotOptimize(p);
  }
}

void BM_ApfStep(benchmark::State& st) {
  plan(st, Strategy::kExpert, AvoidAction::kBypassBody);
}
BENCHMARK(BM_ApfStep);
void BM_ApfStepSphere(benchmark::State& st) {
  plan(st, Strategy::kExpert, AvoidAction::kBypassSphere);
}
BENCHMARK(BM_ApfStepSphere);
void BM_ApfStepKeepAway(benchmark::State& st) {
  plan(st, Strategy::kExpert, AvoidAction::kKeepAway);
}
BENCHMARK(BM_ApfStepKeepAway);
void BM_ApfContinue(benchmark::State& st) {
  plan(st, Strategy::kExpert, AvoidAction::kContinue);
}
BENCHMARK(BM_ApfContinue);
// The guard's cost per person nobody tracks: the CONTINUE step (CLIK + guard) with 0, 1 (the
// single point of before) and 4 (every slot) untracked points 0.4-0.7 m around the flange, on
// top of the tracked person.
void BM_ApfContinueUntracked(benchmark::State& st) {
  Scene s;
  const Eigen::Vector3d f = flange_pose(model(), kQ).translation();
  const std::array<Eigen::Vector3d, 4> around = {
      Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(-0.6, 0, 0), Eigen::Vector3d(0, 0.7, 0),
      Eigen::Vector3d(0, -0.4, 0.2)};
  for (int i = 0; i < st.range(0); ++i) {
    s.in.scene.untracked.add({f + around[static_cast<std::size_t>(i)], 0.0}, 0.4 + 0.1 * i);
  }
  s.in.situation = assess(s.safety, s.in.scene);
  s.in.action = AvoidAction::kContinue;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.in.scene.q_rad);
    PlanStep p = plan_step(Strategy::kExpert, s.in, s.state);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_ApfContinueUntracked)->Arg(0)->Arg(1)->Arg(4);
void BM_FlaccoStep(benchmark::State& st) {
  plan(st, Strategy::kFlacco, AvoidAction::kContinue);
}
BENCHMARK(BM_FlaccoStep);

}  // namespace
}  // namespace aca
