// Every input the fuzzers ever crashed on (tests/fuzz/regressions/<entry>/) and every hand-made
// seed (tests/fuzz/seeds/<entry>/), fed to the same entry function as the libFuzzer target, in
// the ordinary build (g++; the sanitizer build runs this suite too). Each input runs in a child
// process, so a crash names its file and the others still run.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_entries.hpp"
#include "tests/support/paths.hpp"

namespace aca::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs entry on the file's bytes in a child; the child's exit status (0: survived).
int replay(Entry entry, const fs::path& file) {
  const std::vector<std::uint8_t> bytes = read_bytes(file);
  const pid_t child = ::fork();
  if (child == 0) _exit(entry(bytes.data(), bytes.size()));
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int replay_folder(const std::string& folder) {
  int inputs = 0;
  for (const NamedEntry& e : kEntries) {
    const fs::path dir = fs::path(test::source_dir()) / "tests/fuzz" / folder / e.name;
    if (!fs::is_directory(dir)) continue;
    for (const auto& file : fs::directory_iterator(dir)) {
      if (!file.is_regular_file()) continue;
      EXPECT_EQ(replay(e.entry, file.path()), 0) << e.name << ": " << file.path().string();
      ++inputs;
    }
  }
  return inputs;
}

TEST(FuzzReplay, EveryStoredCrashInputIsHandled) {
  EXPECT_GT(replay_folder("regressions"), 0);
}

TEST(FuzzReplay, EverySeedIsHandled) {
  EXPECT_GT(replay_folder("seeds"), 0);
}

// A folder that names no entry would be skipped silently.
TEST(FuzzReplay, EveryFolderNamesAnEntry) {
  for (const char* folder : {"regressions", "seeds", "dict"}) {
    const fs::path dir = fs::path(test::source_dir()) / "tests/fuzz" / folder;
    if (!fs::is_directory(dir)) continue;
    for (const auto& sub : fs::directory_iterator(dir)) {
      const std::string name = sub.path().stem().string();
      bool known = false;
      for (const NamedEntry& e : kEntries) known = known || name == e.name;
      EXPECT_TRUE(known) << sub.path().string();
    }
  }
}

}  // namespace
}  // namespace aca::fuzz
