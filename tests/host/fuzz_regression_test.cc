// Replays every input under tests/fuzz/regressions/<target>/ (inputs that once broke an
// invariant or a sanitizer, now fixed) and the seed corpora under tests/fuzz/corpus/<target>/
// through the same entry points the libFuzzer targets use (tests/fuzz/fuzz_entries.h), in the
// normal host suite (ASan + UBSan in the host preset).
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "../fuzz/fuzz_entries.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> Inputs(const std::string& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return files;
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    if (e.is_regular_file() && e.path().filename().string().rfind('.', 0) != 0) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::uint8_t> Bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void Replay(const char* kind) {
  std::size_t replayed = 0;
  for (const beckon::fuzz::Entry& entry : beckon::fuzz::kEntries) {
    const std::string folder = std::string(BECKON_SOURCE_DIR) + "/tests/fuzz/" + kind + "/" + entry.name;
    for (const fs::path& input : Inputs(folder)) {
      INFO(entry.name, ": ", input.string());
      const std::vector<std::uint8_t> bytes = Bytes(input);
      CHECK_NOTHROW(entry.run(bytes.data(), bytes.size()));
      ++replayed;
    }
  }
  MESSAGE(replayed, " ", kind, " inputs replayed");
  CHECK(replayed > 0);
}

}  // namespace

TEST_CASE("fuzz: every regression input passes its entry point") { Replay("regressions"); }

TEST_CASE("fuzz: every seed input passes its entry point") { Replay("corpus"); }
