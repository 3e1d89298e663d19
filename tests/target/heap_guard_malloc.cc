// Must NOT link: calls malloc. tests/target proves the heap guard rejects it.
#include <cstdlib>

namespace {
void* volatile sink;
volatile std::size_t size = 16U;
}  // namespace

int main() {
  sink = std::malloc(size);
  return sink == nullptr ? 1 : 0;
}
