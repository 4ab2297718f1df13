// The fault campaign's goal (issue 18 part 4): every fault kind in every phase reaches the stop
// at most 1 cycle after its first evidence, and no run ends in RUN. The full table is `make
// fault-campaign` (docs/reliability.md, ~1 minute); this test runs every kind while the arm
// avoids (the person closest, the arm moving) and one kind in every phase, so a regression of
// any kind's reaction fails here.
#include <gtest/gtest.h>

#include "platform/campaign/fault_campaign.hpp"
#include "platform/config/config_loader.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

campaign::Campaign run(const std::vector<sim::FaultKind>& kinds,
                       const std::vector<campaign::Phase>& phases) {
  const sim::ScenarioLoad s =
      sim::load_scenario(test::source_dir() + "/scenarios/fault_campaign.toml");
  EXPECT_TRUE(s.ok) << s.error;
  const auto config = config::load_config(s.scenario.config_path);
  EXPECT_TRUE(config.config.has_value()) << config.error;
  return campaign::run_campaign(*config.config, s.scenario, kinds, phases);
}

std::string describe(const campaign::CaseResult& r) {
  return std::string(sim::to_string(r.kind)) + " in " + campaign::to_string(r.phase) +
         ": evidence " + std::to_string(r.evidence_cycle) + ", stop " +
         std::to_string(r.stop_cycle) + ", final " + r.final_state + " " + r.note;
}

TEST(FaultCampaign, EveryKindWhileAvoidingStopsWithinOneCycle) {
  const campaign::Campaign c = run(campaign::campaign_kinds(), {campaign::Phase::kAvoiding});
  ASSERT_TRUE(c.error.empty()) << c.error;
  ASSERT_EQ(c.rows.size(), campaign::campaign_kinds().size());
  for (const campaign::CaseResult& r : c.rows) {
    EXPECT_TRUE(r.ok) << describe(r);
    EXPECT_NE(r.final_state, "RUN") << describe(r);
    // The arm was moving in these phases: every fault has evidence and a stop.
    EXPECT_GE(r.evidence_cycle, r.inject_cycle) << describe(r);
    EXPECT_GE(r.reaction_cycles, 0) << describe(r);
    EXPECT_LE(r.reaction_cycles, 1) << describe(r);
    EXPECT_GE(r.stop_distance_m, 0.0) << describe(r);
  }
}

// Blank frames in every phase: the phases come in their order, and a covered lens from the
// start never lets the arm start (the learned background of blank frames is no view).
TEST(FaultCampaign, BlankFramesInEveryPhaseAndThePhasesInOrder) {
  const campaign::Campaign c = run({sim::FaultKind::kBlankFrames}, campaign::campaign_phases());
  ASSERT_TRUE(c.error.empty()) << c.error;
  for (int p = 1; p < campaign::kPhaseCount; ++p) {
    EXPECT_GT(c.moments.t_s[p], c.moments.t_s[p - 1]) << campaign::to_string(campaign::Phase(p));
  }
  for (const campaign::CaseResult& r : c.rows) EXPECT_TRUE(r.ok) << describe(r);
  const campaign::CaseResult& booting = c.rows.front();
  EXPECT_EQ(booting.seen, "READY");  // before the drives were enabled
  EXPECT_EQ(booting.final_state, "READY") << describe(booting);
  EXPECT_LT(booting.stop_distance_m, 1e-4) << describe(booting);
}

}  // namespace
}  // namespace aca
