#pragma once
// The data sets beside the repository, ../shared/data (the MSRC-12 subset, msrc12-more, all six
// kinect2-laban takes), are not part of a clone. A test that reads one starts with
// BECKON_NEEDS_SHARED("msrc12"): where that folder is missing the test prints
// "SKIPPED: needs <folder> ..." and returns before any check; ctest reads the line
// (SKIP_REGULAR_EXPRESSION, tests/host/CMakeLists.txt) and reports the test as skipped. Where
// the folder is there, the test runs as it always did.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace beckon::test {

inline const std::string& SharedDataDir() {
  static const std::string dir = BECKON_SHARED_DATA_DIR;
  return dir;
}

/// True (and says so) when ../shared/data/<folder> is not there.
inline bool SharedDataMissing(const std::string& folder) {
  const std::string path = SharedDataDir() + "/" + folder;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return false;
  MESSAGE("SKIPPED: needs " << path << " (the data beside the repository, not part of a clone)");
  return true;
}

}  // namespace beckon::test

#define BECKON_NEEDS_SHARED(folder)                                    \
  do {                                                                 \
    if (::beckon::test::SharedDataMissing(folder)) return;             \
  } while (false)
