// The commissioning record: written and read back as written; valid only for the config it was
// measured with, with every step run and passed; a record that does not parse is an error at its
// line and counts as no record.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "platform/commission/commissioning_record.hpp"
#include "platform/config/config_loader.hpp"

namespace aca::commission {
namespace {

class RecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "record_test_" + std::to_string(getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir_);
    record_ = dir_ + "/record.toml";
    config_path_ = dir_ + "/cell.toml";
    write(config_path_, "[commissioning]\nrequired = true\nrecord = \"" + record_ + "\"\n");
  }
  static void write(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
  }
  Config config() const {
    const config::LoadResult r = config::load_config(config_path_);
    EXPECT_TRUE(r.config.has_value()) << r.error;
    return r.config.value_or(Config{});
  }
  Record complete_record() const {
    Record rec;
    std::string error;
    rec.aca_version = "test";
    rec.config_file = config_path_;
    rec.config_hash = config_file_hash(config_path_, error);
    rec.written_utc = utc_now();
    for (const std::string_view name : kStepNames) {
      StepResult s;
      s.name = std::string(name);
      s.passed = true;
      s.time_utc = utc_now();
      s.message = "ok \"quoted\"";
      s.measured = {{"values_rad", "[0.1, -0.2]"}, {"count", "6"}};
      rec.put(s);
    }
    return rec;
  }
  std::string dir_, record_, config_path_;
};

TEST_F(RecordTest, WrittenAndReadBackAsWritten) {
  const Record rec = complete_record();
  std::string error;
  ASSERT_TRUE(write_record(record_, rec, error)) << error;
  Record back;
  ASSERT_TRUE(read_record(record_, back, error)) << error;
  EXPECT_EQ(back.config_hash, rec.config_hash);
  ASSERT_EQ(back.steps.size(), kStepNames.size());
  EXPECT_EQ(back.step("jog")->message, "ok \"quoted\"");
  // The values come back as TOML text, in the table's (alphabetical) order.
  ASSERT_EQ(back.step("jog")->measured.size(), 2u);
  EXPECT_EQ(back.step("jog")->measured[0].first, "count");
  EXPECT_EQ(back.step("jog")->measured[0].second, "6");
  EXPECT_EQ(back.step("jog")->measured[1].first, "values_rad");
  EXPECT_EQ(back.step("jog")->measured[1].second.rfind("[ 0.1", 0), 0u);
  EXPECT_NE(back.step("jog")->measured[1].second.find(", -0.2"), std::string::npos);
  EXPECT_TRUE(check_record(config(), config_path_).valid);
}

TEST_F(RecordTest, AnEditedConfigInvalidatesIt) {
  std::string error;
  ASSERT_TRUE(write_record(record_, complete_record(), error));
  std::ofstream(config_path_, std::ios::app) << "# an edit\n";
  const RecordCheck check = check_record(config(), config_path_);
  EXPECT_FALSE(check.valid);
  EXPECT_NE(check.reason.find("the config changed since commissioning"), std::string::npos)
      << check.reason;
}

TEST_F(RecordTest, AFailedOrMissingStepInvalidatesIt) {
  Record rec = complete_record();
  StepResult jog = *rec.step("jog");
  jog.passed = false;
  jog.message = "J2: wrong way";
  rec.put(jog);
  std::string error;
  ASSERT_TRUE(write_record(record_, rec, error));
  RecordCheck check = check_record(config(), config_path_);
  EXPECT_FALSE(check.valid);
  EXPECT_NE(check.reason.find("step jog failed: J2: wrong way"), std::string::npos) << check.reason;

  jog.passed = true;
  rec.put(jog);
  rec.steps.erase(rec.steps.begin() + 3);  // path
  ASSERT_TRUE(write_record(record_, rec, error));
  check = check_record(config(), config_path_);
  EXPECT_NE(check.reason.find("step path not run"), std::string::npos) << check.reason;
}

TEST_F(RecordTest, NoRecordIsNotValid) {
  const RecordCheck check = check_record(config(), config_path_);
  EXPECT_FALSE(check.valid);
  EXPECT_NE(check.reason.find("no commissioning record"), std::string::npos) << check.reason;
}

TEST_F(RecordTest, AGarbageRecordIsAnErrorAtItsLineAndNoRecord) {
  const struct {
    std::string text;
    std::string expect;
  } cases[] = {
      {"format = 1\naca_version = \"x\"\nconfig_hash = [\n", record_ + ":3:"},
      {"format = 2\n", record_ + ":1: format"},
      {std::string("\x01\x02\xff garbage\n"), record_ + ":"},
      {"format = 1\naca_version = \"x\"\nconfig_file = \"c\"\nconfig_hash = \"h\"\n"
       "written_utc = \"t\"\n[steps.jog]\npassed = \"yes\"\ntime_utc = \"t\"\n",
       record_ + ":7: steps.jog.passed"},
      {"format = 1\naca_version = \"x\"\nconfig_file = \"c\"\nconfig_hash = \"h\"\n"
       "written_utc = \"t\"\n[steps.dance]\npassed = true\n",
       record_ + ":6: steps.dance"},
  };
  for (const auto& c : cases) {
    write(record_, c.text);
    Record rec;
    std::string error;
    EXPECT_FALSE(read_record(record_, rec, error)) << c.text;
    EXPECT_EQ(error.rfind(c.expect, 0), 0u) << error;
    const RecordCheck check = check_record(config(), config_path_);
    EXPECT_FALSE(check.valid);
    EXPECT_NE(check.reason.find("(treated as no record)"), std::string::npos) << check.reason;
  }
}

TEST(CommissioningRequired, ByTheKeyOrByRealDrives) {
  Config c;
  EXPECT_FALSE(commissioning_required(c));
  c.commissioning.required = true;
  EXPECT_TRUE(commissioning_required(c));
  c.commissioning.required = false;
  c.drives.bus.backend = CanBackend::kSocketCan;
  EXPECT_TRUE(commissioning_required(c));
}

}  // namespace
}  // namespace aca::commission
