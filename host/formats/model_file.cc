#include "formats/model_file.h"
#include "formats/file_kind.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

namespace beckon::host {
namespace {

[[noreturn]] void Fail(const std::string& path, const char* what, int error) {
  throw std::runtime_error(path + ": " + what + ": " + std::strerror(error));
}

// Writes all of data to fd, retrying short writes and EINTR.
bool WriteAll(int fd, const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

std::string Folder(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

const char* ExplainImageStatus(Status status) {
  switch (status) {
    case Status::kTruncatedImage: return "the file is shorter than the image it starts; it was cut off";
    case Status::kBadMagic: return "this is not a beckon model image";
    case Status::kBadVersion: return "the image was written by another version of beckon";
    case Status::kBadChecksum: return "the image is damaged (CRC-32 mismatch)";
    case Status::kWrongModelKind: return "the image holds the other learner (GNG vs kNN)";
    case Status::kCapacityMismatch: return "the image was saved by an engine of another capacity";
    case Status::kConfigMismatch:
      return "the model was learned with other settings (engine options, data options or scaling ranges); "
             "use the same options, or another model file";
    case Status::kImageNonFinite:
    case Status::kImageBadReward:
    case Status::kImageBadCount:
    case Status::kImageBadEdge:
    case Status::kCorruptImage: return "the image has a valid checksum but impossible content";
    case Status::kBufferTooSmall: return "the image does not fit its buffer";
    case Status::kUnsupportedFeature:
      return "the model needs a feature this build of beckon left out (BECKON_WITH_* build options; "
             "docs/porting.md, \"Picking features at compile time\")";
    default: return "the image was refused";
  }
}

namespace {

/// What a save of `path` replaces: the file itself, never what a symbolic link points to.
struct Target {
  std::string path;
  bool exists = false;
  mode_t mode = 0;
};

/// A link is refused, not followed (issue 24): in a shared folder (a sticky, world-writable one
/// such as /tmp) another user can plant one, and a save through it would overwrite a file of
/// the user running beckon. Replacing the link by a regular file would silently leave the file
/// the user linked to stale; refusing says so and names where the link points.
Target Resolve(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return Target{path, false, 0};
    Fail(path, "cannot stat", errno);
  }
  if (S_ISLNK(st.st_mode)) {
    std::error_code ec;
    const std::filesystem::path to = std::filesystem::read_symlink(path, ec);
    throw std::runtime_error(path + ": is a symbolic link" + (ec ? std::string() : " to " + to.string()) +
                             "; beckon never saves through a link (someone else may have planted it): give the real "
                             "file's path, or remove the link");
  }
  if (!S_ISREG(st.st_mode)) {
    throw std::runtime_error(path + ": is " + std::string(FileKindName(st.st_mode)) + ", not a model file beckon can replace");
  }
  if ((st.st_mode & 0222) == 0) {
    throw std::runtime_error(path + ": is write-protected (mode " + std::to_string((st.st_mode >> 6) & 7) +
                             std::to_string((st.st_mode >> 3) & 7) + std::to_string(st.st_mode & 7) +
                             "); beckon does not replace it: chmod u+w it, or choose another file");
  }
  return Target{path, true, st.st_mode};
}

}  // namespace

void CheckWritable(const std::string& path) {
  const Target target = Resolve(path);
  const std::string folder = Folder(target.path);
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0) Fail(folder, "the folder is not there", errno);
  if (!S_ISDIR(st.st_mode)) throw std::runtime_error(folder + ": is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0) Fail(folder, "cannot write in the folder", errno);
}

void WriteFileAtomically(const std::string& path, const std::uint8_t* data, std::size_t size) {
  const Target target = Resolve(path);
  const std::string tmp = target.path + ".tmp";
  // A stale temporary (a save that died) is replaced; O_EXCL | O_NOFOLLOW: never through a link.
  if (::unlink(tmp.c_str()) != 0 && errno != ENOENT) Fail(tmp, "cannot remove the stale temporary", errno);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) Fail(tmp, "cannot create", errno);
  auto fail = [&](const std::string& what, int error) {
    ::close(fd);
    ::unlink(tmp.c_str());
    Fail(tmp, what.c_str(), error);
  };
  if (target.exists && ::fchmod(fd, target.mode & 07777) != 0) fail("cannot keep the permissions", errno);
  if (!WriteAll(fd, data, size)) fail("cannot write", errno == 0 ? EIO : errno);
  if (::fsync(fd) != 0) fail("cannot fsync", errno);
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    Fail(tmp, "cannot close", error);
  }
  // rename() replaces the name itself: a link planted after the check above is replaced, never
  // written through (and in a sticky folder the kernel refuses to replace another user's entry).
  if (::rename(tmp.c_str(), target.path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    Fail(target.path, "cannot replace", error);
  }
  // The rename itself is durable once the folder is synced. Some file systems refuse to
  // fsync a directory (EINVAL); the replacement is still atomic there.
  const std::string folder = Folder(target.path);
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    const int rc = ::fsync(dir);
    const int error = errno;
    ::close(dir);
    if (rc != 0 && error != EINVAL && error != EROFS) Fail(folder, "cannot fsync the folder", error);
  }
}

std::string ForeignFileReason(const std::string& path) {
  // O_NOFOLLOW | O_NONBLOCK: a link or a FIFO is not read here (CheckWritable refuses them).
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return "";  // absent (or not readable: CheckWritable and the save say why)
  struct stat st {};
  std::uint8_t head[4] = {};
  ssize_t n = 0;
  const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  if (regular && st.st_size > 0) {
    do {
      n = ::read(fd, head, sizeof head);
    } while (n < 0 && errno == EINTR);
  }
  ::close(fd);
  if (!regular || st.st_size == 0) return "";  // nothing to lose, or refused elsewhere
  const std::uint32_t magic = static_cast<std::uint32_t>(head[0]) | (static_cast<std::uint32_t>(head[1]) << 8) |
                              (static_cast<std::uint32_t>(head[2]) << 16) | (static_cast<std::uint32_t>(head[3]) << 24);
  if (n == 4 && magic == kModelImageMagic) return "";
  return path + ": the file exists and is not a beckon model image (" + std::to_string(st.st_size) +
         " bytes, not starting with BKMI)";
}

std::optional<std::vector<std::uint8_t>> ReadFileBytes(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return std::nullopt;
    Fail(path, "cannot open", errno);
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int error = errno;
    ::close(fd);
    Fail(path, "cannot stat", error);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw std::runtime_error(path + ": is " + std::string(FileKindName(st.st_mode)) + ", not a regular file");
  }
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    ::close(fd);
    throw std::runtime_error(path + ": " + std::to_string(st.st_size) + " bytes, too large for a model image (at most " +
                             std::to_string(max_bytes) + ")");
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(st.st_size));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      Fail(path, "cannot read", error);
    }
    if (n == 0) break;  // shrank meanwhile: what was read is checked by the image loader
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  bytes.resize(done);
  return bytes;
}

bool FileModelStore::Exists() const {
  struct stat st {};
  return ::stat(path_.c_str(), &st) == 0;
}

}  // namespace beckon::host
