// Robot model cost per control cycle: forward kinematics, the flange Jacobian, one CLIK step,
// and (for comparison in the same run) the path sample + capsules the cycle also needs.
#include <benchmark/benchmark.h>

#include "firmware/robot/capsules.hpp"
#include "firmware/robot/ik.hpp"
#include "firmware/robot/path.hpp"

namespace aca {
namespace {

const RobotModel& model() {
  static const RobotModel m{RobotConfig{}};
  return m;
}

const JointVector kQ = joint_vector(0.3, 0.4, -0.2, 0.5, 0.6, -0.7);

void BM_ForwardKinematics(benchmark::State& state) {
  LinkFrames frames;
  JointVector q = kQ;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    forward_kinematics(model(), q, frames);
    benchmark::DoNotOptimize(frames);
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_Jacobian(benchmark::State& state) {
  Jacobian6 j;
  JointVector q = kQ;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    flange_jacobian(model(), q, j);  // includes its forward kinematics
    benchmark::DoNotOptimize(j);
  }
}
BENCHMARK(BM_Jacobian);

void BM_IkStep(benchmark::State& state) {
  const WorkingPath path(model().config().path);
  PathState st;
  st.s_m = 0.3;
  st.s_dot_mps = 0.4;
  const PoseTarget target = path.target(st);
  JointVector q = solve_ik(model(), model().config().home_q_rad,
                           Eigen::Isometry3d(Eigen::Translation3d(target.p_base_m)))
                      .q_rad;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    IkStepResult r = ik_step(model(), q, target, 0.004);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_IkStep);

void BM_ArmCapsules(benchmark::State& state) {
  ArmCapsules c;
  JointVector q = kQ;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(arm_capsules(model(), q, c));
  }
}
BENCHMARK(BM_ArmCapsules);

void BM_PathAdvanceAndTarget(benchmark::State& state) {
  const WorkingPath path(model().config().path);
  PathState st;
  for (auto _ : state) {
    path.advance(st, 0.004);
    PoseTarget t = path.target(st);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_PathAdvanceAndTarget);

}  // namespace
}  // namespace aca
