// Writes the binary seed corpora (model_image, engine_calls) into <dir>/<target>/seed_<n>.
//   fuzz_seeds tests/fuzz/corpus
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fuzz_entries.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds <corpus dir>\n");
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path root = argv[1];
  const std::pair<const char*, std::vector<std::vector<std::uint8_t>>> sets[] = {
      {"model_image", beckon::fuzz::ModelImageSeeds()}, {"engine_calls", beckon::fuzz::EngineCallSeeds()}};
  for (const auto& [name, seeds] : sets) {
    fs::create_directories(root / name);
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      const fs::path path = root / name / ("seed_" + std::to_string(i));
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(seeds[i].data()), static_cast<std::streamsize>(seeds[i].size()));
      std::printf("%s (%zu bytes)\n", path.c_str(), seeds[i].size());
    }
  }
  return 0;
}
