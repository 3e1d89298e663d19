#pragma once
// Model images in files: the one store every writer of model files uses (replay, experiment,
// teach). docs/model-image.md ("Model files") states the promises; in short:
//
// - Save writes a temporary beside the file (PATH.tmp), fsyncs it, renames it over PATH and
//   fsyncs the folder. rename() is atomic on POSIX file systems, so after a crash PATH holds the
//   old image or the new one, never a mix. A failed save (a full disk, EFBIG, EIO) removes its
//   temporary and throws; PATH is untouched.
// - A symbolic link is refused, never followed (another user may have planted it in a shared
//   folder); rename() replaces a name, so a link planted during a save is not written through
//   either. A write-protected file (no write bit in its mode) is refused, not
//   replaced: the user protected it. An existing file keeps its permission bits.
// - Reading opens without blocking (a FIFO never hangs), accepts only regular files, and
//   refuses a file larger than kMaxModelFileBytes before reading a byte.
// The image's own CRC and checks (LoadModelImage) catch anything else.
//
// Host only: std::string, std::vector, exceptions (std::runtime_error, ModelFileError).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "beckon/engine.h"
#include "beckon/model_image.h"
#include "beckon/status.h"

namespace beckon::host {

/// Files larger than this are refused before they are read: far beyond any model image
/// (the largest production image, KnnEngine, is 47.7 KB), small enough to read at once.
inline constexpr std::size_t kMaxModelFileBytes = std::size_t{16} << 20;

/// Writes data to path atomically (see above). Throws std::runtime_error naming the path,
/// the step and the system error.
void WriteFileAtomically(const std::string& path, const std::uint8_t* data, std::size_t size);

/// Throws std::runtime_error if a later WriteFileAtomically(path) is bound to fail for a reason
/// known now: the folder does not exist or is not writable, the path is a folder, a FIFO or a
/// device, or the file is write-protected. Commands call it before a long computation.
void CheckWritable(const std::string& path);

/// "" if a save to path would replace nothing of value: no file, an empty file, or a model image
/// (it starts with the magic "BKMI"); otherwise why the file is someone's other data ("PATH:
/// the file exists and is not a beckon model image (N bytes, ...)"). Commands that write a
/// model without reading it first (experiment --model) refuse such a file unless --force.
std::string ForeignFileReason(const std::string& path);

/// The whole file, or nullopt if it does not exist. Throws std::runtime_error if it exists
/// but cannot be read, is not a regular file, or is larger than max_bytes.
std::optional<std::vector<std::uint8_t>> ReadFileBytes(const std::string& path,
                                                       std::size_t max_bytes = kMaxModelFileBytes);

/// One sentence on what a model-image status means for the user ("the model was learned with
/// other settings ...").
const char* ExplainImageStatus(Status status);

/// A model file whose image an engine refused: what() is "PATH: not a usable model image:
/// STATUS-NAME (explanation)".
class ModelFileError : public std::runtime_error {
 public:
  ModelFileError(const std::string& path, Status status)
      : std::runtime_error(path + ": not a usable model image: " + StatusName(status) + " (" +
                           ExplainImageStatus(status) + ")"),
        status_(status) {}
  Status status() const { return status_; }

 private:
  Status status_;
};

class FileModelStore {
 public:
  explicit FileModelStore(std::string path) : path_(std::move(path)) {}
  const std::string& path() const { return path_; }

  /// True if the file exists.
  bool Exists() const;

  /// Saves the engine's image atomically. Throws std::runtime_error on an I/O error.
  template <class Model>
  void Save(const Engine<Model>& engine) const {
    std::vector<std::uint8_t> buffer(ModelImageCapacity<Model>());
    std::size_t size = 0;
    const Status s = SaveModelImage(engine, buffer.data(), buffer.size(), &size);
    if (s != Status::kOk) throw ModelFileError(path_, s);
    WriteFileAtomically(path_, buffer.data(), size);
  }

  /// Loads the file into the engine (Init it with the model's config first). False if the
  /// file does not exist (the engine is unchanged); throws ModelFileError if the engine
  /// refuses the image (unchanged too), std::runtime_error on an I/O error.
  template <class Model>
  bool Load(Engine<Model>& engine) const {
    const std::optional<std::vector<std::uint8_t>> bytes = ReadFileBytes(path_, kMaxModelFileBytes);
    if (!bytes) return false;
    const Status s = LoadModelImage(engine, bytes->data(), bytes->size());
    if (s != Status::kOk) throw ModelFileError(path_, s);
    return true;
  }

 private:
  std::string path_;
};

}  // namespace beckon::host
