// aca suite-merge REPORT... [--report FILE]: the shard reports of one suite (aca sim --suite N
// --shard I/M --report ...), run on one machine or many, into the report the whole suite run on
// one machine writes (docs/suites.md). Exit 2 when the reports are not the shards of one suite.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "platform/app/commands.hpp"
#include "platform/suite/suite_report.hpp"

namespace aca::app {
namespace {

constexpr const char* kUsage = "usage: aca suite-merge SHARD.json... [--report FILE.json]\n";

}  // namespace

const char* const kSuiteMergeUsage = kUsage;

int cmd_suite_merge(int argc, char** argv) {
  std::vector<std::string> paths;
  std::string out_path;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--report") == 0 && i + 1 < argc) {
      out_path = argv[++i];
    } else if (std::strcmp(argv[i], "--help") == 0) {
      std::printf("%s", kUsage);
      return 0;
    } else if (std::strncmp(argv[i], "--", 2) == 0) {
      std::fprintf(stderr, "aca suite-merge: unknown option '%s'\n%s", argv[i], kUsage);
      return 2;
    } else {
      paths.emplace_back(argv[i]);
    }
  }
  if (paths.empty()) {
    std::fprintf(stderr, "aca suite-merge: no shard reports\n%s", kUsage);
    return 2;
  }
  std::vector<suite::SuiteReport> shards;
  for (const std::string& path : paths) {
    suite::SuiteReportLoad load = suite::read_suite_report(path);
    if (!load.ok) {
      std::fprintf(stderr, "%s\n", load.error.c_str());
      return 2;
    }
    shards.push_back(std::move(load.report));
  }
  const suite::SuiteReportLoad merged = suite::merge_shards(shards, paths);
  if (!merged.ok) {
    std::fprintf(stderr, "%s\n", merged.error.c_str());
    return 2;
  }
  suite::print_suite_summary(stdout, merged.report);
  std::string error;
  if (!out_path.empty() && !suite::write_suite_report(out_path, merged.report, &error)) {
    std::fprintf(stderr, "aca suite-merge: %s\n", error.c_str());
    return 1;
  }
  return 0;
}

}  // namespace aca::app
