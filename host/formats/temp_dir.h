#pragma once
// A private folder, removed with everything in it when the object goes out of scope: the
// one temp-folder helper of the harness (uploads), the host tests and the fuzz entries.
// Header only, so the fuzz project (which compiles a few host sources) can use it too.
#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace beckon::host {

class TempDir {
 public:
  /// A fresh folder base/prefix-XXXXXX (base: the system temp folder when empty).
  /// Throws std::runtime_error when it cannot be made.
  explicit TempDir(const std::string& prefix = "beckon", std::filesystem::path base = {}) {
    if (base.empty()) base = std::filesystem::temp_directory_path();
    std::string pattern = (base / (prefix + "-XXXXXX")).string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot create a temporary folder in " + base.string());
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    // A test may have made the folder read-only (a save that must fail); undo that first.
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all, ec);
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }

  /// Writes bytes exactly (no newline translation) to the file name in this folder and
  /// returns its path. Throws std::runtime_error when the file cannot be written.
  std::string Write(const std::string& name, std::string_view bytes) const {
    const std::string path = Path(name);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) throw std::runtime_error("cannot create " + path);
    const bool written = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    if (std::fclose(f) != 0 || !written) throw std::runtime_error("cannot write " + path);
    return path;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace beckon::host
