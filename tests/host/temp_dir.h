#pragma once
// The host tests' temp folder: beckon::host::TempDir (formats/temp_dir.h) named for tests.
#include "formats/temp_dir.h"

namespace beckon::test {

class TempDir : public host::TempDir {
 public:
  TempDir() : host::TempDir("beckon-test") {}
};

}  // namespace beckon::test
