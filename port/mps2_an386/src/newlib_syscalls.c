// The newlib system calls that stdio (printf, iostream: the doctest runner) needs, on the
// semihosting console. Only images built with beckon_target_image(HOSTED) link it.
#include <errno.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/stat.h>
#include <sys/time.h>

#include "beckon/board/board.h"

int _write(int fd, const char* buffer, int length);
int _read(int fd, char* buffer, int length);
int _close(int fd);
int _lseek(int fd, int offset, int whence);
int _fstat(int fd, struct stat* st);
int _isatty(int fd);
int _getpid(void);
int _kill(int pid, int signal);
int _open(const char* path, int flags, int mode);
int _gettimeofday(struct timeval* tv, void* tz);

int _write(int fd, const char* buffer, int length) {
  if (length < 0) {
    errno = EINVAL;
    return -1;
  }
  beckon_board_write(fd, buffer, (size_t)length);
  return length;
}

int _read(int fd, char* buffer, int length) {
  (void)fd;
  (void)buffer;
  (void)length;
  return 0;  // end of file: the port has no input
}

int _close(int fd) {
  (void)fd;
  errno = EBADF;
  return -1;
}

int _lseek(int fd, int offset, int whence) {
  (void)fd;
  (void)offset;
  (void)whence;
  errno = ESPIPE;
  return -1;
}

int _fstat(int fd, struct stat* st) {
  (void)fd;
  st->st_mode = S_IFCHR;  // a character device: line buffered like a terminal
  return 0;
}

int _isatty(int fd) { return fd >= 0 && fd <= 2; }

int _getpid(void) { return 1; }

int _kill(int pid, int signal) {
  (void)pid;
  (void)signal;
  errno = EINVAL;
  return -1;
}

int _open(const char* path, int flags, int mode) {
  (void)path;
  (void)flags;
  (void)mode;
  errno = ENOSYS;  // no file system: output files (doctest --out) cannot be opened
  return -1;
}

// Time since reset from the board's tick counter (std::chrono::system_clock, doctest's timer).
int _gettimeofday(struct timeval* tv, void* tz) {
  (void)tz;
  if (tv != NULL) {
    const uint64_t us = beckon_board_ticks() / (BECKON_BOARD_CPU_HZ / 1000000U);
    tv->tv_sec = (time_t)(us / 1000000U);
    tv->tv_usec = (suseconds_t)(us % 1000000U);
  }
  return 0;
}
