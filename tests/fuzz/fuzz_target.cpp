// One libFuzzer binary per entry of fuzz_entries.h: CMake compiles this file
// once per target with LMSCKF_FUZZ_ENTRY set to the entry's function.
#include "fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)lmsckf::fuzz::LMSCKF_FUZZ_ENTRY(data, size);
  return 0;
}
