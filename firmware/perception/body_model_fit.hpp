#pragma once
// Model-based skeleton fit (issue 7): the body model's 14 bone cylinders
// (firmware/tracking/body_model.hpp) fitted to one person candidate's depth points by a few
// iterations of articulated ICP, started from the tracker's prediction of the joints at the
// frame's capture time (docs/perception.md, "Skeleton"):
//  - an evenly subsampled set of the candidate's points (at most kMaxFitPoints);
//  - each point goes to the bone whose cylinder surface is nearest (points farther than a gate
//    shrinking over the iterations are outliers);
//  - the camera sees only the front of a cylinder: a point says the bone's axis lies at the
//    bone's radius behind it, so each point asks for the axis to move (across the bone) to there;
//  - the moves of all points are distributed to the bones' two joints by the point's position
//    along the bone, solved jointly (one 45x45 least-squares system per iteration: a bone's
//    points constrain its joints only across the bone, damped so that a joint without points,
//    or a direction no bone constrains, does not move);
//  - the body model's bone lengths are re-imposed (joints without points stay where predicted);
//  - the first iterations move the whole body as one (a late prediction is mostly a shifted
//    body, and limbs close to the trunk would otherwise hand their points to it).
// The same fit also runs from the frame's first-detection initialisation (skeleton_fit.hpp); the
// one that explains more points wins (a prediction that went wrong does not lock the fit in).
// Joints without supporting points keep their start and come out invisible (confidence 0):
// the tracker must not take its own prediction back as a measurement. A fit whose points do not
// fit (large mean residual, few inliers, a torso without points) is reported as diverged and the
// caller keeps the initialisation.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "core/skeleton.hpp"
#include "firmware/perception/segmentation.hpp"
#include "firmware/tracking/body_model.hpp"

namespace aca::perception {

// The tracker's joints at the frame's capture time, in the Kinect frame.
struct SkeletonPrior {
  bool valid = false;
  std::array<Eigen::Vector3d, kJointCount> joint_kinect_m{};
};

inline constexpr int kMaxFitPoints = 1024;  // 2048 doubled the time per frame (10 ms)

enum class FitVerdict : std::uint8_t {
  kConverged,
  kTooFewPoints,  // the candidate has too few points for a fit
  kResidual,      // the points do not lie on the model (mean surface distance too large)
  kOutliers,      // too few points near the model: the prediction is elsewhere
  kTorsoUnseen,   // the trunk has too few points: the whole pose is unanchored
};

struct FitReport {
  FitVerdict verdict = FitVerdict::kTooFewPoints;
  int points = 0;                // points used (subsampled)
  int inliers = 0;               // of them within the final gate
  int torso_points = 0;          // inliers on the trunk bone
  int iterations = 0;            // iterations run
  float mean_residual_m = 0;     // mean |distance to the nearest cylinder surface| of the inliers
  int supported_joints = 0;      // joints with enough points to be observed
  bool from_prediction = false;  // the fit started from the prediction won (else: from the
                                 // frame's initialisation)
};

class BodyModelFit {
 public:
  // out holds this frame's first-detection initialisation on entry. The fit runs from the
  // prediction and from the initialisation and keeps the better; when that converged, it fills
  // joints, confidence and visible of out (not its time, sequence or person_detected) and
  // returns true; false (out untouched): report().verdict says why. bone_scale: the person's
  // bones over the body model's nominal lengths (person_track.hpp; 1: nominal).
  bool fit(const std::array<std::uint16_t, kGridCells>& depth_mm,
           const std::array<std::uint16_t, kGridCells>& labels, const Component& person,
           const GridRays& rays, const SkeletonPrior& prior, SkeletonMeasurement& out,
           float bone_scale = 1.0f);
  const FitReport& report() const { return report_; }

 private:
  struct Bone {
    Eigen::Vector3f a, ab;  // parent joint, parent -> child
    float inv_len2, radius_m;
    Eigen::Vector3f mid;  // the bone's midpoint
    float reach_m;        // half its length + its radius: the cylinder lies in that ball
  };
  // A bone's sums over its points (weights wa = 1 - t, wb = t of its two joints).
  struct BoneSums {
    double aa, ab, bb;
    Eigen::Vector3d ra, rb;  // sum of wa * move, wb * move
  };
  static constexpr int kUnknowns = 3 * kJointCount;
  using Normal = Eigen::Matrix<double, kUnknowns, kUnknowns>;
  using Rhs = Eigen::Matrix<double, kUnknowns, 1>;

  void collect_points(const std::array<std::uint16_t, kGridCells>& depth_mm,
                      const std::array<std::uint16_t, kGridCells>& labels, const Component& person,
                      const GridRays& rays);
  void set_bones();
  // The nearest bone (child joint, or -1 beyond the gate) of points [first, first + kLanes).
  static constexpr int kLanes = 8;
  struct Assignment {
    std::array<float, kLanes> s;     // distance to that bone's cylinder surface
    std::array<float, kLanes> t;     // position along it (unclamped)
    std::array<float, kLanes> bone;  // as a float lane (exact for 1..14)
  };
  void assign_block(int first, float gate_m, Assignment& out) const;
  // One assignment + correction pass with outlier gate gate_m, moving the whole body as one
  // (rigid) or every joint on its own; returns the largest joint move.
  float iterate(float gate_m, bool rigid);
  // Adds the corrections of the points [first, first + n) of corr_ (all on bone `child`, in
  // point order) to its sums.
  void add_corrections(int child, int first, int n);
  // The joints' moves: least squares over all bones' sums, each bone's block projected across it
  // (rigid: one move shared by all joints).
  void solve_moves(bool rigid);
  void impose_lengths();
  void chain_lengths();
  FitVerdict verdict() const;
  void set_lengths(float scale);
  // One fit from start with the lengths set; result in joint_, support_, report_.
  void run_from(const std::array<Eigen::Vector3d, kJointCount>& start);
  bool better_than(const FitReport& other) const;

  static_assert(kMaxFitPoints % kLanes == 0);
  std::array<Eigen::Vector3f, kMaxFitPoints> points_;
  std::array<float, kMaxFitPoints> px_, py_, pz_;  // points_ by coordinate
  std::array<Eigen::Vector3f, kJointCount> axis_;  // unit axis of each bone (by child joint)
  // This iteration's correcting points grouped by bone, in point order within each bone (a
  // bone's sums see only its own points, so their order is the scalar form's), by coordinate and
  // t along the bone; padded by a packet for the last one's unused lanes.
  struct Corrections {
    std::array<float, kMaxFitPoints + kLanes> x, y, z, t;
    std::array<int, kMaxFitPoints> point, bone;  // in point order, before grouping
    std::array<float, kMaxFitPoints> point_t;
  };
  Corrections corr_{};
  int count_ = 0;
  std::array<Eigen::Vector3f, kJointCount> joint_;  // current estimate, Kinect frame
  std::array<float, kJointCount> length_m_;         // length of the bone ending at j
  std::array<Bone, kJointCount> bone_;              // indexed by the child joint (1..14)
  std::array<float, kJointCount> support_;          // summed point weights per joint
  std::array<BoneSums, kJointCount> sums_;          // indexed by the child joint
  Normal normal_;
  Rhs rhs_, move_;
  FitReport report_;
  std::array<Eigen::Vector3f, kJointCount> best_joint_;  // the first start's result
  std::array<float, kJointCount> best_support_;
  FitReport best_report_;
};

}  // namespace aca::perception
