// One libFuzzer target: BECKON_FUZZ_ENTRY names the entry point (fuzz_entries.h).
#include <cstddef>
#include <cstdint>

#include "fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return BECKON_FUZZ_ENTRY(data, size);
}
