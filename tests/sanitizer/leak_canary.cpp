// The sanitizer build's own check that tests/lsan.supp hides only system libraries: run with
// "leak", this program loses a buffer allocated in Sensei's code, and LeakSanitizer must fail it
// under the same LSAN_OPTIONS as every test; run with "free", it frees the buffer and must pass.
// Built and registered only when SENSEI_SANITIZE is on (`./run.sh test asan`).
#include <cstdio>
#include <cstring>
#include <thread>

namespace sensei::tests {
namespace {

// Written through a volatile pointer, so that the allocation cannot be elided.
char* volatile last_buffer = nullptr;

// Allocates 4 KiB and frees it or not. It runs on a thread of its own that has ended before the
// leak check, so no stale copy of the pointer survives in main's registers or stack (with
// optimisation, such a copy hides the leak from LeakSanitizer's scan).
void allocate_buffer(bool free_it) {
  std::thread worker([free_it] {
    last_buffer = new char[4096];
    std::memset(last_buffer, 1, 4096);
    if (free_it) delete[] last_buffer;
    last_buffer = nullptr;  // the only pointer to the buffer is gone
  });
  worker.join();
}

}  // namespace
}  // namespace sensei::tests

int main(int argc, char** argv) {
  if (argc != 2 || (std::strcmp(argv[1], "leak") != 0 && std::strcmp(argv[1], "free") != 0)) {
    std::fprintf(stderr, "usage: leak_canary leak|free\n");
    return 2;
  }
  sensei::tests::allocate_buffer(std::strcmp(argv[1], "free") == 0);
  return 0;
}
