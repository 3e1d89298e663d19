#include "beckon/port/host/file_model_store.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace beckon::port::host {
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
    default: return "the image was refused";
  }
}

void WriteFileAtomically(const std::string& path, const std::uint8_t* data, std::size_t size) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) Fail(tmp, "cannot create", errno);
  if (!WriteAll(fd, data, size)) {
    const int error = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    Fail(tmp, "cannot write", error);
  }
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    Fail(tmp, "cannot fsync", error);
  }
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    Fail(tmp, "cannot close", error);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    Fail(path, "cannot replace", error);
  }
  // The rename itself is durable once the folder is synced. Some file systems refuse to
  // fsync a directory (EINVAL); the replacement is still atomic there.
  const std::string folder = Folder(path);
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    const int rc = ::fsync(dir);
    const int error = errno;
    ::close(dir);
    if (rc != 0 && error != EINVAL && error != EROFS) Fail(folder, "cannot fsync the folder", error);
  }
}

std::optional<std::vector<std::uint8_t>> ReadFileBytes(const std::string& path, std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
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
    throw std::runtime_error(path + ": not a regular file");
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

}  // namespace beckon::port::host
