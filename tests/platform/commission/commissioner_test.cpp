// aca commission's steps against the simulated cell's drives (virtual time, so each run takes a
// fraction of a second): a correct cell passes every step; a drive that turns the wrong way or
// whose zero is off fails the jog step and names the joint; soft limits beyond the mechanical
// range, and a path outside the fence, fail theirs.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "platform/commission/commission_cells.hpp"
#include "platform/commission/commissioner.hpp"
#include "platform/config/config_loader.hpp"
#include "tests/support/paths.hpp"

namespace aca::commission {
namespace {

Config sim_config(const std::string& extra = "") {
  std::string text = "[drives.bus]\nbackend = \"sim\"\n" + extra;
  const config::LoadResult r = config::load_config_text(text, "test.toml");
  EXPECT_TRUE(r.config.has_value()) << r.error;
  return r.config.value_or(Config{});
}

std::string measured(const StepResult& r, const std::string& key) {
  for (const auto& [k, v] : r.measured) {
    if (k == key) return v;
  }
  return "";
}

TEST(Commissioner, ACorrectSimulatedCellPassesEveryStep) {
  const Config config = sim_config();
  SimCommissionCell cell(config);
  Commissioner c(config, cell, {});
  for (const std::string_view name : kStepNames) {
    const StepResult r = c.run(name);
    EXPECT_TRUE(r.passed) << name << ": " << r.message;
    EXPECT_EQ(r.name, name);
    EXPECT_FALSE(r.time_utc.empty());
  }
}

TEST(Commissioner, TheJogReadsBackThreeDegreesAtReducedSpeed) {
  const Config config = sim_config();
  SimCommissionCell cell(config);
  Commissioner c(config, cell, {});
  const StepResult r = c.run("jog");
  ASSERT_TRUE(r.passed) << r.message;
  EXPECT_NE(measured(r, "direction_ok").find("true, true, true, true, true, true"),
            std::string::npos);
  const double peak = std::stod(measured(r, "peak_tcp_speed_mps"));
  EXPECT_GT(peak, 0.01);  // the arm moved
  EXPECT_LE(peak, config.operator_ui.reduced_speed_mps);
  // Each joint came back to where it started.
  for (int j = 0; j < kArmJoints; ++j)
    EXPECT_LT(std::abs(cell.drive(j).q_rad() - config.robot.home_q_rad[j]), 1e-4) << j;
}

TEST(Commissioner, AnInvertedDriveFailsTheJogAndNamesTheJoint) {
  const Config config = sim_config();
  SimCommissionCell cell(config);
  cell.drive(1).set_polarity_inverted(true);
  Commissioner c(config, cell, {});
  const StepResult r = c.run("jog");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.message.find("J2: the encoder (0x6063) moved -3.000 deg for +3.000 deg"),
            std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("drives.joints.direction"), std::string::npos);
  EXPECT_EQ(r.message.find("J1"), std::string::npos) << r.message;  // only the wrong joint
  EXPECT_NE(measured(r, "direction_ok").find("true, false, true"), std::string::npos);
}

TEST(Commissioner, AShiftedZeroFailsTheJogWithTheOffset) {
  const Config config = sim_config();
  SimCommissionCell cell(config);
  const JointUnits units(config.drives.joints[2]);
  cell.drive(2).set_home_offset_counts(
      static_cast<std::int32_t>(std::lround(2.0 * M_PI / 180.0 * units.counts_per_rad())));
  Commissioner c(config, cell, {});
  const StepResult r = c.run("jog");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.message.find("J3: position actual (0x6064) is +2.000 deg off the encoder"),
            std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("drives.joints.offset_rad"), std::string::npos);
}

TEST(Commissioner, AWrongIdentityFailsTheDrivesStep) {
  const Config config = sim_config("[drives.identity]\nvendor_id = 0x1234\n");
  SimCommissionCell cell(config);
  Commissioner c(config, cell, {});
  const StepResult r = c.run("drives");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.message.find("identity"), std::string::npos) << r.message;
}

TEST(Commissioner, SoftLimitsBeyondTheMechanicalRangeFail) {
  const Config config = sim_config("[robot.limits]\nq_max_deg = [170, 140, 175, 180, 215, 270]\n");
  SimCommissionCell cell(config);
  Commissioner c(config, cell, {});
  const StepResult r = c.run("limits");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.message.find("J3: soft limits [-70.00, 175.00] deg beyond the mechanical range"),
            std::string::npos)
      << r.message;
}

TEST(Commissioner, AWaypointOutsideTheFenceFailsThePath) {
  const Config config = sim_config("[commissioning]\ncell_max_base_m = [1.5, 1.5, 0.4]\n");
  SimCommissionCell cell(config);
  Commissioner c(config, cell, {});
  const StepResult r = c.run("path");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.message.find("outside the cell"), std::string::npos) << r.message;
  EXPECT_TRUE(Commissioner(sim_config(), cell, {}).run("path").passed);
}

TEST(Commissioner, TheKinectPoseIsComparedWithTheCalibration) {
  const Config config = sim_config("[camera]\nbackend = \"freenect\"\n");
  SimCommissionCell cell(config);
  EXPECT_NE(Commissioner(config, cell, {}).run("kinect_pose").message.find("needs --views"),
            std::string::npos);
  CommissionOptions options;
  Eigen::Isometry3d pose = base_from_kinect(config.camera.mount);
  options.calibrate = [&](Eigen::Isometry3d& out, std::string&) {
    out = pose;
    return true;
  };
  EXPECT_TRUE(Commissioner(config, cell, options).run("kinect_pose").passed);
  pose.translation().x() += 0.05;  // the Kinect is 5 cm elsewhere than the config says
  const StepResult r = Commissioner(config, cell, options).run("kinect_pose");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.message.find("0.050 m"), std::string::npos) << r.message;
}

TEST(Commissioner, ThePersonInTheBackgroundRecordingFailsTheBackground) {
  const Config config = sim_config("[camera]\nbackend = \"freenect\"\n");
  SimCommissionCell cell(config);
  CommissionOptions options;
  BackgroundSummary summary{60, 30, 0, 0};
  options.learn_background = [&](BackgroundSummary& out, std::string&) {
    out = summary;
    return true;
  };
  EXPECT_TRUE(Commissioner(config, cell, options).run("background").passed);
  summary.person_frames = 4;
  EXPECT_FALSE(Commissioner(config, cell, options).run("background").passed);
  summary = {30, 30, 0, 0};  // never past learning
  EXPECT_FALSE(Commissioner(config, cell, options).run("background").passed);
}

}  // namespace
}  // namespace aca::commission

namespace aca::commission {
namespace {

// An enabling device the test holds and lets go of; the e-stop stays released.
class Input final : public hal::DigitalInput {
 public:
  explicit Input(CommissionCell& cell) : cell_(cell) {}
  hal::DigitalReading read() override { return {true, active, cell_.now()}; }
  bool active = true;

 private:
  CommissionCell& cell_;
};

// The simulated drives with the relay's two inputs wired; the enabling device is let go of
// release_after_s into the run.
class RelayCell final : public CommissionCell {
 public:
  RelayCell(const Config& config, double release_after_s)
      : sim_(config), release_at_(from_seconds(release_after_s)) {}
  hal::CanPort& port() override { return sim_.port(); }
  TimeNs now() override { return sim_.now(); }
  void wait_until(TimeNs t) override {
    sim_.wait_until(t);
    if (t >= release_at_) enabling_.active = false;
  }
  hal::DigitalInput* enabling() override { return &enabling_; }
  hal::DigitalInput* estop() override { return &estop_; }
  SimCommissionCell& sim() { return sim_; }

 private:
  SimCommissionCell sim_;
  TimeNs release_at_;
  Input enabling_{*this};
  Input estop_{*this};
};

TEST(CommissionerInputs, TheJogRunsWhileTheEnablingDeviceIsHeld) {
  const Config config = sim_config();
  RelayCell cell(config, 1e9);
  EXPECT_TRUE(Commissioner(config, cell, {}).run("jog").passed);
}

TEST(CommissionerInputs, LettingGoOfTheEnablingDeviceStopsTheJog) {
  const Config config = sim_config();
  RelayCell cell(config, 1.0);  // after the boot, during the jogs
  Commissioner c(config, cell, {});
  const StepResult r = c.run("jog");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.message.find(": jog stopped: enabling_released"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find("J6"), std::string::npos) << r.message;  // it stopped before J6
}

}  // namespace
}  // namespace aca::commission
