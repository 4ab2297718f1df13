#pragma once
// `aca commission`'s steps (docs/commissioning.md) against a cell's drives through the firmware's
// own DriveMaster: drives (boot, identity, configuration), jog (zero and direction of each
// joint, jogged at the loop's reduced speed and read back), limits (soft within the arm's
// mechanical range), path (the working path within the limits and the cell's fence),
// kinect_pose and background (a depth camera's; aca calibrate's and perception's own code,
// handed in by platform/app). Each step returns its StepResult for the record. Tool code: heap.
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "core/time.hpp"
#include "firmware/control/config.hpp"
#include "firmware/drives/drive_master.hpp"
#include "firmware/robot/kinematics.hpp"
#include "hal/can_port.hpp"
#include "hal/digital_input.hpp"
#include "platform/commission/commissioning_record.hpp"

namespace aca::commission {

// The cell's drives as commissioning sees them: a CAN port and time. A simulated cell advances
// its drives to t in wait_until(); a real one sleeps until t.
class CommissionCell {
 public:
  virtual ~CommissionCell() = default;
  virtual hal::CanPort& port() = 0;
  virtual TimeNs now() = 0;
  virtual void wait_until(TimeNs t) = 0;
  // The safety relay's enabling device and e-stop, read at each cycle (nullptr: not wired). A
  // jog moves only while both allow motion, judged as the control loop judges them.
  virtual hal::DigitalInput* enabling() { return nullptr; }
  virtual hal::DigitalInput* estop() { return nullptr; }
};

// What learning the empty cell's background from a recording gave (perception's verdicts).
struct BackgroundSummary {
  int frames = 0;
  int learning_frames = 0;    // spent learning the background
  int person_frames = 0;      // after learning, frames in which perception saw a person
  int no_reading_frames = 0;  // after learning, frames without readings
};

// The recording showed the empty cell: frames after learning, none with a person or without
// readings. Only then is a background stored (aca calibrate --background, the background step).
inline bool empty_cell_confirmed(const BackgroundSummary& s) {
  return s.frames > s.learning_frames && s.person_frames == 0 && s.no_reading_frames == 0;
}

struct CommissionOptions {
  // The Kinect's pose from aca calibrate's views (false with why); unset: no views given.
  std::function<bool(Eigen::Isometry3d& base_from_kinect, std::string& error)> calibrate;
  // The background learned from a recording of the empty cell; unset: no recording given.
  std::function<bool(BackgroundSummary& summary, std::string& error)> learn_background;
};

// Tolerances of the checks (docs/commissioning.md).
inline constexpr double kJogDeg = 3.0;              // each joint's jog
inline constexpr double kJogDeltaTolerance = 0.02;  // |read back - commanded| / commanded
inline constexpr double kZeroToleranceRad = 0.1 * M_PI / 180.0;
inline constexpr double kJogJointSpeedFraction = 0.1;  // of qd_max, besides the TCP's limit
inline constexpr double kJogAccelFraction = 0.25;      // of qdd_max
inline constexpr double kMountToleranceM = 0.02;       // config mount vs calibration
inline constexpr double kMountToleranceRad = 1.0 * M_PI / 180.0;
inline constexpr double kPathErrorToleranceM = 0.01;  // the CLIK's flange vs the path
// Real drives: how long the jog waits for the operator to hold the enabling device.
inline constexpr double kHoldEnablingTimeoutS = 30.0;

class Commissioner {
 public:
  Commissioner(const Config& config, CommissionCell& cell, CommissionOptions options);
  ~Commissioner();  // an orderly end of the drives (CiA 402 shutdown, pre-operational)

  // Runs one step by its name (kStepNames); an unknown name is a failed result.
  StepResult run(std::string_view step);

 private:
  StepResult drives();
  StepResult jog();
  StepResult limits();
  StepResult path();
  StepResult kinect_pose();
  StepResult background();

  void cycle(const JointVector& q_target_rad, bool enable);
  bool boot(std::string& why);
  bool enable(std::string& why);
  bool settle(const JointVector& q_target_rad, std::string& why);
  bool read_internal(int joint, std::int32_t& counts, std::string& why);
  // The relay's verdict now (true when nothing is wired); why when it stops motion.
  bool motion_allowed(std::string& why);
  // Jogs joint j by delta_rad from the standstill at q_from; the peak TCP speed seen into peak.
  bool move_joint(int j, double delta_rad, double& peak_tcp_mps, std::string& why);
  std::string fault_text() const;

  const Config& config_;
  CommissionCell& cell_;
  CommissionOptions options_;
  std::unique_ptr<DriveMaster> master_;
  RobotModel robot_;
  TimeNs period_ns_;
  TimeNs t_ = 0;
  TimeNs inputs_since_ = 0;  // when the inputs began to be expected (the first input pending)
  bool booted_ = false;
  JointVector q_cmd_rad_ = JointVector::Zero();
};

}  // namespace aca::commission
