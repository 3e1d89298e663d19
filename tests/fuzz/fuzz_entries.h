#pragma once
// Fuzz entry points (issue 5): each takes arbitrary bytes, feeds them to one input path of
// beckon and checks what must hold whatever the input. They are shared by the libFuzzer
// targets (tests/fuzz, clang -fsanitize=fuzzer,address,undefined) and by the regression
// suite (tests/host/fuzz_regression_test.cc replays tests/fuzz/regressions/<target>/*).
//
// An entry returns normally for every input it handles as documented (a reader's ReadError
// is a handled input); a broken invariant throws InvariantViolation (the fuzzer reports it
// as a crash via std::terminate); memory and UB errors are the sanitizers' to find.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

namespace beckon::fuzz {

class InvariantViolation : public std::exception {
 public:
  explicit InvariantViolation(std::string what) : what_(std::move(what)) {}
  const char* what() const noexcept override { return what_.c_str(); }

 private:
  std::string what_;
};

/// MSRC-12 reader: the bytes up to a line "--tagstream--" are the .csv, the rest (if any)
/// its .tagstream. Then windows (HAND_RIGHT and active hand).
int Msrc12(const std::uint8_t* data, std::size_t size);
/// Kinect v2 reader (forced and auto-detected), then windows.
int Kinect2(const std::uint8_t* data, std::size_t size);
/// beckon CSV reader (forced and auto-detected), then windows; a recording it reads must
/// write back (WriteBeckonCsv) and read again to the same frames and tags.
int BeckonCsv(const std::uint8_t* data, std::size_t size);
/// Model image loader: byte 0 picks the engine (GNG 4 / GNG 100 / kNN 4 / kNN 64) and
/// whether to repair the size field and CRC first (so the content checks get exercised);
/// the rest is the image. A refused image leaves the engine byte-identical; an accepted one
/// saves back to the same bytes and the engine keeps working.
int ModelImage(const std::uint8_t* data, std::size_t size);
/// Engine call sequences: bytes -> PushFrame / Decide / DecideOn / Reward / Pretrain / Init /
/// save-load with arbitrary floats (NaN, Inf, huge, denormal) on a GNG or kNN engine; after
/// each call the engine's own image must load (every model invariant), and a refused call
/// must change nothing.
int EngineCalls(const std::uint8_t* data, std::size_t size);

/// Seed inputs for ModelImage (images of trained engines, with their mode byte) and for
/// EngineCalls (call sequences that fill windows, decide, reward and save): what
/// tests/fuzz/corpus/{model_image,engine_calls}/ was generated from (fuzz_seeds).
std::vector<std::vector<std::uint8_t>> ModelImageSeeds();
std::vector<std::vector<std::uint8_t>> EngineCallSeeds();

struct Entry {
  const char* name;  ///< the target's name: its corpus and regression folder
  int (*run)(const std::uint8_t*, std::size_t);
};
inline constexpr Entry kEntries[] = {
    {"msrc12", &Msrc12},         {"kinect2", &Kinect2},          {"beckon_csv", &BeckonCsv},
    {"model_image", &ModelImage}, {"engine_calls", &EngineCalls},
};

}  // namespace beckon::fuzz
