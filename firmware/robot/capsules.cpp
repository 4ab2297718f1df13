#include "firmware/robot/capsules.hpp"

namespace aca {

int arm_capsules(const RobotModel& model, const LinkFrames& frames, ArmCapsules& out) {
  const CapsuleSet& set = model.config().capsules;
  for (int i = 0; i < kMaxArmCapsules; ++i) {
    Capsule& c = out[static_cast<std::size_t>(i)];
    if (i >= set.count) {
      c = Capsule{};
      continue;
    }
    const CapsuleSpec& spec = set.capsules[static_cast<std::size_t>(i)];
    const Eigen::Isometry3d& base_t_link = frames[static_cast<std::size_t>(spec.link)];
    c.a_base_m = base_t_link * spec.a_link_m;
    c.b_base_m = base_t_link * spec.b_link_m;
    c.radius_m = spec.radius_m;
  }
  return set.count;
}

int arm_capsules(const RobotModel& model, const JointVector& q, ArmCapsules& out) {
  LinkFrames frames;
  forward_kinematics(model, q, frames);
  return arm_capsules(model, frames, out);
}

}  // namespace aca
