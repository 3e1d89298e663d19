// Must NOT link: uses operator new. tests/target proves the heap guard rejects it.
namespace {
int* volatile sink;
volatile int value = 7;
}  // namespace

int main() {
  sink = new int(value);
  return *sink == 7 ? 0 : 1;
}
