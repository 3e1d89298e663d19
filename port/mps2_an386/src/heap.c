// The heap for images that may use one (only the doctest runner: doctest allocates). It is
// a separate library so that firmware and the size image cannot link it by accident, and
// the heap guard (ld/heap_guard.ld) rejects any image that defines _sbrk anyway.
#include <errno.h>
#include <stddef.h>
#include <stdint.h>

extern char __HeapBase[];
extern char __HeapLimit[];

void* _sbrk(ptrdiff_t increment);

void* _sbrk(ptrdiff_t increment) {
  static char* brk = __HeapBase;
  if (increment > __HeapLimit - brk || increment < __HeapBase - brk) {
    errno = ENOMEM;
    return (void*)-1;
  }
  char* previous = brk;
  brk += increment;
  return previous;
}
