#include "allocator.h"

#include <malloc.h>

namespace dtmpc::cli {

bool tune_allocator_for_repeated_solves() {
  constexpr int kMiB = 1 << 20;
  bool ok = mallopt(M_MMAP_THRESHOLD, 64 * kMiB) == 1;
  ok = mallopt(M_TRIM_THRESHOLD, 256 * kMiB) == 1 && ok;
  ok = mallopt(M_TOP_PAD, 64 * kMiB) == 1 && ok;
  return ok;
}

}  // namespace dtmpc::cli
