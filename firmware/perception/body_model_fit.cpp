#include "firmware/perception/body_model_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "core/packet_sqrt.hpp"

namespace aca::perception {
namespace {

constexpr int kIterations = 16;
constexpr int kRigidIterations = 3;    // the first ones move the whole body as one
constexpr float kConvergedM = 0.001f;  // stop when no joint moves more than this
// Outlier gate on a point's distance to the nearest cylinder surface: wide at first (the
// prediction may be 10-15 cm off), shrinking by kGateShrink per iteration down to a few
// depth-noise sigmas (14 mm at 3 m), reached at the 5th iteration.
constexpr float kGateFirstM = 0.25f, kGateLastM = 0.08f, kGateShrink = 0.7f;
// A joint is observed when the weights of its points (1 - t resp. t along each of its bones)
// sum to this; fewer and it keeps the prediction.
constexpr float kMinSupport = 6.0f;
// Tikhonov damping of every joint's move, in point weights: a joint without points stays put.
constexpr double kDamping = 2.0;
// Divergence: the fit is refused (the caller falls back to the initialisation) when...
constexpr int kMinPoints = 100;             // ... the candidate has fewer points;
constexpr float kMaxMeanResidualM = 0.04f;  // ... its inliers lie farther from the surface;
constexpr float kMinInlierFraction = 0.8f;  // ... fewer of its points are near the model;
constexpr int kMinTorsoPoints = 30;         // ... the trunk has fewer points.
constexpr int kLengthSweeps = 4;
constexpr int kTrunk = index(Joint::kHipCenter);  // the trunk bone: shoulder centre -> hip centre

constexpr int parent_of(int joint) {
  return kJointParent[static_cast<std::size_t>(joint)];
}

}  // namespace

// Every stride-th cell of the candidate in scan order: an even subsample of its surface.
void BodyModelFit::collect_points(const std::array<std::uint16_t, kGridCells>& depth_mm,
                                  const std::array<std::uint16_t, kGridCells>& labels,
                                  const Component& person, const GridRays& rays) {
  const int stride = std::max(1, (person.cells + kMaxFitPoints - 1) / kMaxFitPoints);
  count_ = 0;
  int seen = 0;
  const int first = person.row_min * kGridWidth, last = (person.row_max + 1) * kGridWidth;
  for (int cell = first; cell < last && count_ < kMaxFitPoints; ++cell) {
    if (labels[cell] != person.label || seen++ % stride != 0) continue;
    points_[count_++] = rays.point(cell, depth_mm[cell] * 1e-3f);
  }
  // The same points by coordinate for assign_block; the last block's unused lanes are computed
  // and ignored.
  for (int i = 0; i < count_; ++i) {
    px_[i] = points_[i].x();
    py_[i] = points_[i].y();
    pz_[i] = points_[i].z();
  }
  for (int i = count_; i < (count_ + kLanes - 1) / kLanes * kLanes; ++i)
    px_[i] = py_[i] = pz_[i] = 0.0f;
}

void BodyModelFit::set_bones() {
  for (int j = 1; j < kJointCount; ++j) {
    Bone& b = bone_[j];
    b.a = joint_[parent_of(j)];
    b.ab = joint_[j] - b.a;
    b.inv_len2 = 1.0f / std::max(b.ab.squaredNorm(), 1e-6f);
    b.radius_m = static_cast<float>(bone_radius(j, length_m_[j]));
    axis_[j] = b.ab * std::sqrt(b.inv_len2);
    b.mid = b.a + 0.5f * b.ab;
    b.reach_m = 0.5f * b.ab.norm() + b.radius_m;
  }
}

// Point p on bone `child` at t in [0, 1]: the visible surface is in front of the axis, so the
// axis belongs at radius r behind p, along the radial direction that faces the camera (the
// camera is at the origin: facing it means pointing against p). The move is across the bone
// only (along its axis a cylinder says nothing) and is shared by the two joints as (1-t, t).
// A packet of the bone's points at a time, with the scalar form's IEEE operations in its order
// (Eigen sums a Vector3f as x + (y + z); its branch and normalized()'s as selects), then the
// double sums point by point in order: the same bits.
void BodyModelFit::add_corrections(int child, int first, int n) {
  namespace pk = Eigen::internal;
  using Packet = pk::packet_traits<float>::type;
  constexpr int kWidth = pk::packet_traits<float>::size;
  const Bone& b = bone_[child];
  const Eigen::Vector3f& axis = axis_[child];
  const Packet zero = pk::pset1<Packet>(0.0f);
  const Packet ux = pk::pset1<Packet>(axis.x()), uy = pk::pset1<Packet>(axis.y()),
               uz = pk::pset1<Packet>(axis.z());
  const Packet radius = pk::pset1<Packet>(b.radius_m);
  const auto dot = [](const Packet& x0, const Packet& y0, const Packet& z0, const Packet& x1,
                      const Packet& y1, const Packet& z1) {
    return pk::padd(pk::pmul(x0, x1), pk::padd(pk::pmul(y0, y1), pk::pmul(z0, z1)));
  };
  BoneSums& sum = sums_[child];
  for (int v = 0; v < n; v += kWidth) {
    const auto i = static_cast<std::size_t>(first + v);
    const Packet px = pk::ploadu<Packet>(&corr_.x[i]), py = pk::ploadu<Packet>(&corr_.y[i]),
                 pz = pk::ploadu<Packet>(&corr_.z[i]), t = pk::ploadu<Packet>(&corr_.t[i]);
    const Packet cx =
        pk::padd(pk::pset1<Packet>(b.a.x()), pk::pmul(t, pk::pset1<Packet>(b.ab.x())));
    const Packet cy =
        pk::padd(pk::pset1<Packet>(b.a.y()), pk::pmul(t, pk::pset1<Packet>(b.ab.y())));
    const Packet cz =
        pk::padd(pk::pset1<Packet>(b.a.z()), pk::pmul(t, pk::pset1<Packet>(b.ab.z())));
    Packet rx = pk::psub(px, cx), ry = pk::psub(py, cy), rz = pk::psub(pz, cz);
    const Packet along = dot(rx, ry, rz, ux, uy, uz);
    rx = pk::psub(rx, pk::pmul(along, ux));
    ry = pk::psub(ry, pk::pmul(along, uy));
    rz = pk::psub(rz, pk::pmul(along, uz));
    // The axis in front of the point: it belongs behind it, seen from the camera.
    const Packet flip = pk::por(pk::pcmp_le(zero, dot(rx, ry, rz, px, py, pz)),
                                pk::pcmp_lt(dot(rx, ry, rz, rx, ry, rz), pk::pset1<Packet>(1e-8f)));
    const Packet nx = pk::pnegate(px), ny = pk::pnegate(py), nz = pk::pnegate(pz);
    const Packet back = dot(nx, ny, nz, ux, uy, uz);
    rx = pk::pselect(flip, pk::psub(nx, pk::pmul(back, ux)), rx);
    ry = pk::pselect(flip, pk::psub(ny, pk::pmul(back, uy)), ry);
    rz = pk::pselect(flip, pk::psub(nz, pk::pmul(back, uz)), rz);
    const Packet norm2 = dot(rx, ry, rz, rx, ry, rz);
    const Packet norm = exact_psqrt(norm2);
    const Packet nonzero = pk::pcmp_lt(zero, norm2);
    rx = pk::pselect(nonzero, pk::pdiv(rx, norm), rx);
    ry = pk::pselect(nonzero, pk::pdiv(ry, norm), ry);
    rz = pk::pselect(nonzero, pk::pdiv(rz, norm), rz);
    Packet mx = pk::psub(pk::psub(px, pk::pmul(rx, radius)), cx);
    Packet my = pk::psub(pk::psub(py, pk::pmul(ry, radius)), cy);
    Packet mz = pk::psub(pk::psub(pz, pk::pmul(rz, radius)), cz);
    const Packet across = dot(mx, my, mz, ux, uy, uz);
    mx = pk::psub(mx, pk::pmul(across, ux));
    my = pk::psub(my, pk::pmul(across, uy));
    mz = pk::psub(mz, pk::pmul(across, uz));
    std::array<float, kWidth> move_x, move_y, move_z;
    pk::pstoreu(move_x.data(), mx);
    pk::pstoreu(move_y.data(), my);
    pk::pstoreu(move_z.data(), mz);
    const int lanes = std::min(kWidth, n - v);
    for (int k = 0; k < lanes; ++k) {
      const double wa = 1.0 - corr_.t[i + k], wb = corr_.t[i + k];
      const Eigen::Vector3d move(move_x[k], move_y[k], move_z[k]);
      sum.aa += wa * wa;
      sum.ab += wa * wb;
      sum.bb += wb * wb;
      sum.ra += wa * move;
      sum.rb += wb * move;
    }
  }
}

// Point residual: P (wa da + wb db) - move, P the projection across the bone (along it a
// cylinder says nothing: e.g. the trunk's points leave its height to the shoulders and hips).
void BodyModelFit::solve_moves(bool rigid) {
  normal_ = Normal::Identity() * kDamping;
  rhs_.setZero();
  if (rigid) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Identity() * kDamping;
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (int j = 1; j < kJointCount; ++j) {
      const BoneSums& sum = sums_[j];
      const Eigen::Vector3d axis = (bone_[j].ab * std::sqrt(bone_[j].inv_len2)).cast<double>();
      a += (sum.aa + 2.0 * sum.ab + sum.bb) *
           (Eigen::Matrix3d::Identity() - axis * axis.transpose());
      r += sum.ra + sum.rb;
    }
    const Eigen::Vector3d shift = a.ldlt().solve(r);
    for (int j = 0; j < kJointCount; ++j) move_.segment<3>(3 * j) = shift;
    return;
  }
  for (int j = 1; j < kJointCount; ++j) {
    const BoneSums& sum = sums_[j];
    if (sum.aa + sum.bb == 0.0) continue;
    const Eigen::Vector3d axis = (bone_[j].ab * std::sqrt(bone_[j].inv_len2)).cast<double>();
    const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - axis * axis.transpose();
    const int a = 3 * parent_of(j), b = 3 * j;
    normal_.block<3, 3>(a, a) += sum.aa * across;
    normal_.block<3, 3>(b, b) += sum.bb * across;
    normal_.block<3, 3>(a, b) += sum.ab * across;
    normal_.block<3, 3>(b, a) += sum.ab * across;
    rhs_.segment<3>(a) += sum.ra;
    rhs_.segment<3>(b) += sum.rb;
  }
  move_ = normal_.ldlt().solve(rhs_);
}

// Each point's nearest bone surface within the gate, a SIMD packet of points at a time (Eigen's
// packet math: SSE on x86-64, plain floats where Eigen does not vectorise). The same IEEE
// operations in the same order as the scalar form, (p - a).dot(ab) and norm() as Eigen sums a
// Vector3f (x + (y + z)), std::clamp as two selects, sqrt per lane: the same bits, several points
// per step.
void BodyModelFit::assign_block(int first, float gate_m, Assignment& out) const {
  namespace pk = Eigen::internal;
  using Packet = pk::packet_traits<float>::type;
  constexpr int kWidth = pk::packet_traits<float>::size;
  static_assert(kLanes % kWidth == 0);
  const Packet zero = pk::pset1<Packet>(0.0f), one = pk::pset1<Packet>(1.0f);
  const Packet margin = pk::pset1<Packet>(1.001f);
  for (int v = 0; v < kLanes; v += kWidth) {
    const auto i = static_cast<std::size_t>(first + v);
    const Packet px = pk::ploadu<Packet>(&px_[i]), py = pk::ploadu<Packet>(&py_[i]),
                 pz = pk::ploadu<Packet>(&pz_[i]);
    Packet best_s = pk::pset1<Packet>(gate_m), best_t = zero, best_bone = pk::pset1<Packet>(-1.0f);
    for (int j = 1; j < kJointCount; ++j) {
      const Bone& b = bone_[j];
      // Cheapest first: no lane within the bone's ball grown by its best distance can get
      // nearer (the same margin as below).
      const Packet mx = pk::psub(px, pk::pset1<Packet>(b.mid.x()));
      const Packet my = pk::psub(py, pk::pset1<Packet>(b.mid.y()));
      const Packet mz = pk::psub(pz, pk::pset1<Packet>(b.mid.z()));
      const Packet ball = pk::padd(pk::pset1<Packet>(b.reach_m), best_s);
      const Packet mid2 = pk::padd(pk::pmul(mx, mx), pk::padd(pk::pmul(my, my), pk::pmul(mz, mz)));
      if (!pk::predux_any(pk::pcmp_lt(mid2, pk::pmul(pk::pmul(ball, ball), margin)))) continue;
      const Packet abx = pk::pset1<Packet>(b.ab.x()), aby = pk::pset1<Packet>(b.ab.y()),
                   abz = pk::pset1<Packet>(b.ab.z());
      const Packet dx = pk::psub(px, pk::pset1<Packet>(b.a.x()));
      const Packet dy = pk::psub(py, pk::pset1<Packet>(b.a.y()));
      const Packet dz = pk::psub(pz, pk::pset1<Packet>(b.a.z()));
      const Packet t =
          pk::pmul(pk::padd(pk::pmul(dx, abx), pk::padd(pk::pmul(dy, aby), pk::pmul(dz, abz))),
                   pk::pset1<Packet>(b.inv_len2));
      const Packet tc =
          pk::pselect(pk::pcmp_lt(t, zero), zero, pk::pselect(pk::pcmp_lt(one, t), one, t));
      const Packet qx = pk::psub(dx, pk::pmul(tc, abx));
      const Packet qy = pk::psub(dy, pk::pmul(tc, aby));
      const Packet qz = pk::psub(dz, pk::pmul(tc, abz));
      const Packet axis2 = pk::padd(pk::pmul(qx, qx), pk::padd(pk::pmul(qy, qy), pk::pmul(qz, qz)));
      // Most bones are far from most points: no lane within radius + best of the axis (with a
      // margin far above float rounding) cannot get nearer, so the exact test below is skipped.
      const Packet reach = pk::padd(pk::pset1<Packet>(b.radius_m), best_s);
      if (!pk::predux_any(pk::pcmp_lt(axis2, pk::pmul(pk::pmul(reach, reach), margin)))) continue;
      const Packet norm = exact_psqrt(axis2);
      const Packet s = pk::pabs(pk::psub(norm, pk::pset1<Packet>(b.radius_m)));
      const Packet nearer = pk::pcmp_lt(s, best_s);
      best_s = pk::pselect(nearer, s, best_s);
      best_t = pk::pselect(nearer, t, best_t);
      best_bone = pk::pselect(nearer, pk::pset1<Packet>(static_cast<float>(j)), best_bone);
    }
    pk::pstoreu(&out.s[static_cast<std::size_t>(v)], best_s);
    pk::pstoreu(&out.t[static_cast<std::size_t>(v)], best_t);
    pk::pstoreu(&out.bone[static_cast<std::size_t>(v)], best_bone);
  }
}

float BodyModelFit::iterate(float gate_m, bool rigid) {
  set_bones();
  for (BoneSums& sum : sums_)
    sum = BoneSums{0.0, 0.0, 0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  support_.fill(0.0f);
  int inliers = 0, torso = 0, corrections = 0;
  float residual = 0.0f;
  std::array<int, kJointCount + 1> bone_first{};  // counts, then each bone's first slot
  Assignment block;
  for (int first = 0; first < count_; first += kLanes) {
    assign_block(first, gate_m, block);
    const int lanes = std::min(kLanes, count_ - first);
    for (int k = 0; k < lanes; ++k) {
      const int best = static_cast<int>(block.bone[k]);
      if (best < 0) continue;
      ++inliers;
      residual += block.s[k];
      torso += best == kTrunk ? 1 : 0;
      // Beyond the bone's ends a point lies on a cap (or on a body part the model lacks): it
      // keeps its bone from taking it, but says nothing about where the axis is.
      const float t = block.t[k];
      if (t < 0.0f || t > 1.0f) continue;
      // The joints' supports are shared between bones: summed here, in point order.
      const double wa = 1.0 - t;
      support_[parent_of(best)] += static_cast<float>(wa);
      support_[best] += t;
      corr_.point[corrections] = first + k;
      corr_.bone[corrections] = best;
      corr_.point_t[corrections] = t;
      ++corrections;
      ++bone_first[best + 1];
    }
  }
  for (int j = 1; j <= kJointCount; ++j) bone_first[j] += bone_first[j - 1];
  std::array<int, kJointCount> slot;
  std::copy_n(bone_first.begin(), kJointCount, slot.begin());
  for (int c = 0; c < corrections; ++c) {
    const int point = corr_.point[c];
    const auto s = static_cast<std::size_t>(slot[corr_.bone[c]]++);
    corr_.x[s] = px_[point];
    corr_.y[s] = py_[point];
    corr_.z[s] = pz_[point];
    corr_.t[s] = corr_.point_t[c];
  }
  for (int j = 1; j < kJointCount; ++j) {
    if (bone_first[j + 1] > bone_first[j]) {
      add_corrections(j, bone_first[j], bone_first[j + 1] - bone_first[j]);
    }
  }
  report_.inliers = inliers;
  report_.torso_points = torso;
  report_.mean_residual_m = inliers > 0 ? residual / inliers : 1e9f;
  solve_moves(rigid);
  float largest = 0.0f;
  for (int j = 0; j < kJointCount; ++j) {
    if (!rigid && support_[j] < kMinSupport) continue;  // unobserved: keeps the prediction
    const Eigen::Vector3f m = move_.segment<3>(3 * j).cast<float>();
    joint_[j] += m;
    largest = std::max(largest, m.norm());
  }
  impose_lengths();
  return largest;
}

// Gauss-Seidel sweeps over the bones whose two joints are both observed, each end moved by half
// the length error. An unobserved joint keeps the prediction (it is reported invisible, so the
// tracker ignores it): it must not hold its observed neighbour back.
void BodyModelFit::impose_lengths() {
  for (int sweep = 0; sweep < kLengthSweeps; ++sweep) {
    for (int j = 1; j < kJointCount; ++j) {
      const int pa = parent_of(j);
      if (support_[pa] < kMinSupport || support_[j] < kMinSupport) continue;
      const Eigen::Vector3f v = joint_[j] - joint_[pa];
      const float len = v.norm();
      if (len < 1e-4f) continue;
      const Eigen::Vector3f half_excess = 0.5f * (len - length_m_[j]) / len * v;
      joint_[pa] += half_excess;
      joint_[j] -= half_excess;
    }
  }
}

FitVerdict BodyModelFit::verdict() const {
  if (report_.mean_residual_m > kMaxMeanResidualM) return FitVerdict::kResidual;
  if (report_.inliers < kMinInlierFraction * count_) return FitVerdict::kOutliers;
  if (report_.torso_points < kMinTorsoPoints) return FitVerdict::kTorsoUnseen;
  return FitVerdict::kConverged;
}

// The body model's nominal bone lengths, scaled to the person's stature (person_track.hpp).
// Neither the prediction's nor the initialisation's: the tracker takes the fit's lengths back,
// so lengths from the prediction shrank frame by frame (its joints never seen start at their
// parent), and the initialisation's legs are short when the blob's bottom is cut off or hidden.
void BodyModelFit::set_lengths(float scale) {
  length_m_[0] = 0.0f;
  for (int j = 1; j < kJointCount; ++j) {
    length_m_[j] =
        scale * static_cast<float>(kBoneStatistics[static_cast<std::size_t>(j)].nominal_length_m);
  }
}

void BodyModelFit::run_from(const std::array<Eigen::Vector3d, kJointCount>& start) {
  for (int j = 0; j < kJointCount; ++j) joint_[j] = start[j].cast<float>();
  float gate = kGateFirstM;
  for (int it = 0; it < kIterations; ++it) {
    report_.iterations = it + 1;
    const bool rigid = it < kRigidIterations;
    const bool last_gate = gate <= kGateLastM;
    if (iterate(gate, rigid) < kConvergedM && last_gate && !rigid) break;
    gate = std::max(kGateLastM, gate * kGateShrink);
  }
  chain_lengths();
  report_.verdict = verdict();
}

// From the root outwards, each child moved along its bone to the bone's length: exact lengths
// (the iterations' sweeps leave some error where the points pull bones short), and a joint's
// position across its bone, which is what its points say, stays.
void BodyModelFit::chain_lengths() {
  for (int j = 1; j < kJointCount; ++j) {
    const Eigen::Vector3f v = joint_[j] - joint_[parent_of(j)];
    const float len = v.norm();
    if (len > 1e-4f) joint_[j] = joint_[parent_of(j)] + v * (length_m_[j] / len);
  }
}

// A converged fit beats one that is not; of two converged ones, the one explaining more points.
bool BodyModelFit::better_than(const FitReport& other) const {
  const bool ok = report_.verdict == FitVerdict::kConverged;
  const bool other_ok = other.verdict == FitVerdict::kConverged;
  if (ok != other_ok) return ok;
  if (report_.inliers != other.inliers) return report_.inliers > other.inliers;
  return report_.mean_residual_m < other.mean_residual_m;
}

bool BodyModelFit::fit(const std::array<std::uint16_t, kGridCells>& depth_mm,
                       const std::array<std::uint16_t, kGridCells>& labels, const Component& person,
                       const GridRays& rays, const SkeletonPrior& prior, SkeletonMeasurement& out,
                       float bone_scale) {
  report_ = FitReport{};
  collect_points(depth_mm, labels, person, rays);
  report_.points = count_;
  if (count_ < kMinPoints) return false;
  // From the prediction, then from this frame's initialisation (out on entry): a prediction
  // that went wrong (a fast turn, joints the tracker never saw) loses to the initialisation.
  set_lengths(bone_scale);
  run_from(prior.joint_kinect_m);
  best_joint_ = joint_;
  best_support_ = support_;
  best_report_ = report_;
  run_from(out.joint_kinect_m);
  if (better_than(best_report_)) {
    report_.from_prediction = false;
  } else {
    joint_ = best_joint_;
    support_ = best_support_;
    report_ = best_report_;
    report_.from_prediction = true;
  }
  if (report_.verdict != FitVerdict::kConverged) return false;
  // A joint without points is where its start put it (the rigid first iterations moved it).
  const std::array<Eigen::Vector3d, kJointCount>& start =
      report_.from_prediction ? prior.joint_kinect_m : out.joint_kinect_m;
  report_.supported_joints = 0;
  for (int j = 0; j < kJointCount; ++j) {
    const bool seen = support_[j] >= kMinSupport;
    report_.supported_joints += seen ? 1 : 0;
    out.joint_kinect_m[j] = seen ? joint_[j].cast<double>() : start[j];
    out.visible[j] = seen;
    out.confidence[j] =
        seen ? 0.6f + 0.3f * std::min(1.0f, support_[j] / (4.0f * kMinSupport)) : 0.0f;
  }
  return true;
}

}  // namespace aca::perception
