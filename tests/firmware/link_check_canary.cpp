// Deliberately forbidden code: the link check must reject this library (WILL_FAIL test).
#include <cstdlib>
#include <stdexcept>

void* LinkCheckCanaryAllocates(std::size_t n) {
  return std::malloc(n);
}
void LinkCheckCanaryThrows() {
  throw std::runtime_error("canary");
}
