// aca fault-campaign: every fault kind x every phase, each its own lockstep run
// (docs/reliability.md).
#include <cstdio>
#include <sstream>

#include "platform/app/args.hpp"
#include "platform/app/commands.hpp"
#include "platform/campaign/fault_campaign.hpp"
#include "platform/config/config_loader.hpp"

namespace aca::app {

const char* const kFaultCampaignUsage =
    "usage: aca fault-campaign --scenario FILE [--kinds K,K...] [--phases P,P...]\n"
    "                          [--markdown FILE]\n"
    "  every fault kind x every phase (booting, idle, tracking, avoiding, returning) as its own\n"
    "  run of the scenario; prints the table (markdown); exit 1 when a reaction is over 1 cycle\n"
    "  or a run ends in RUN\n";

namespace {

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

// Names from a comma list, or every one when the option is absent; false on an unknown name.
template <typename T, typename Name>
bool pick(const Args& args, const char* option, const std::vector<T>& all, Name name,
          std::vector<T>& out) {
  if (!args.has(option)) {
    out = all;
    return true;
  }
  for (const std::string& item : split(args.get(option))) {
    bool found = false;
    for (const T& v : all) {
      if (item == name(v)) out.push_back(v), found = true;
    }
    if (!found) {
      std::fprintf(stderr, "aca fault-campaign: --%s: unknown '%s'\n", option, item.c_str());
      return false;
    }
  }
  return true;
}

}  // namespace

int cmd_fault_campaign(int argc, char** argv) {
  Args args(argc, argv, {"scenario", "kinds", "phases", "markdown"});
  if (!args.ok() || !args.has("scenario")) {
    std::fprintf(stderr, "aca fault-campaign: %s\n%s",
                 args.ok() ? "--scenario is required" : args.error().c_str(), kFaultCampaignUsage);
    return 2;
  }
  const sim::ScenarioLoad scenario = sim::load_scenario(args.get("scenario"));
  if (!scenario.ok) {
    std::fprintf(stderr, "%s\n", scenario.error.c_str());
    return 2;
  }
  const config::LoadResult config = config::load_config(scenario.scenario.config_path);
  if (!config.config) {
    std::fprintf(stderr, "%s\n", config.error.c_str());
    return 2;
  }
  std::vector<sim::FaultKind> kinds;
  std::vector<campaign::Phase> phases;
  const auto kind_name = [](sim::FaultKind k) { return std::string(sim::to_string(k)); };
  const auto phase_name = [](campaign::Phase p) { return std::string(campaign::to_string(p)); };
  if (!pick(args, "kinds", campaign::campaign_kinds(), kind_name, kinds) ||
      !pick(args, "phases", campaign::campaign_phases(), phase_name, phases)) {
    return 2;
  }
  const campaign::Campaign c =
      campaign::run_campaign(*config.config, scenario.scenario, kinds, phases);
  if (!c.error.empty()) {
    std::fprintf(stderr, "aca fault-campaign: %s\n", c.error.c_str());
    return 1;
  }
  campaign::write_markdown(stdout, c);
  if (args.has("markdown")) {
    std::FILE* out = std::fopen(args.get("markdown").c_str(), "w");
    if (out == nullptr) {
      std::fprintf(stderr, "aca fault-campaign: cannot write %s\n", args.get("markdown").c_str());
      return 1;
    }
    campaign::write_markdown(out, c);
    std::fclose(out);
  }
  return c.ok ? 0 : 1;
}

}  // namespace aca::app
