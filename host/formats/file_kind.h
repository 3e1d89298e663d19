#pragma once
// What a path is when it is not a regular file, for the messages of the readers and the model
// store: "is a FIFO, not a regular file".
#include <sys/stat.h>

namespace beckon::host {

/// "a folder", "a FIFO", "a device", "a socket" or "a special file".
inline const char* FileKindName(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

}  // namespace beckon::host
