#include "mumps_counter.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <dlfcn.h>
#include <dmumps_c.h>

namespace dtmpc::internal {
namespace {
thread_local MumpsCounts g_counts;
thread_local bool g_seen = false;
using DmumpsFn = void (*)(DMUMPS_STRUC_C*);
DmumpsFn real_dmumps() {
  static DmumpsFn fn = [] {
    auto f = reinterpret_cast<DmumpsFn>(dlsym(RTLD_NEXT, "dmumps_c"));
    if (f == nullptr) {
      std::fprintf(stderr, "dtmpc: cannot find MUMPS (dmumps_c) behind the call counter: %s\n",
                   dlerror());
      std::abort();
    }
    return f;
  }();
  return fn;
}
}  // namespace

MumpsCounts mumps_counts() { return g_counts; }
void reset_mumps_counts() { g_counts = MumpsCounts{}; }
bool mumps_counting_available() { return g_seen; }

}  // namespace dtmpc::internal

extern "C" void dmumps_c(DMUMPS_STRUC_C* id) {
  using namespace dtmpc::internal;
  g_seen = true;
  switch (id->job) {
    case 1:
      ++g_counts.analyses;
      break;
    case 2:
      ++g_counts.factorizations;
      break;
    case 3:
      ++g_counts.solves;
      break;
    case 4:
      ++g_counts.analyses;
      ++g_counts.factorizations;
      break;
    case 5:
      ++g_counts.factorizations;
      ++g_counts.solves;
      break;
    case 6:
      ++g_counts.analyses;
      ++g_counts.factorizations;
      ++g_counts.solves;
      break;
    default:
      break;
  }
  const auto t0 = std::chrono::steady_clock::now();
  real_dmumps()(id);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  g_counts.seconds += dt;
  // DTMPC_MUMPS_TRACE=1 prints every MUMPS call (job, order, nonzeros, entries
  // in the factors INFOG(9), elimination flops RINFOG(3), wall time).
  static const bool trace = std::getenv("DTMPC_MUMPS_TRACE") != nullptr;
  if (trace) {
    std::fprintf(stderr, "mumps job %d n %d nz %d factors %d flops %.3g: %.3f ms\n", id->job, id->n,
                 id->nz, id->infog[8], id->rinfog[2], dt * 1e3);
  }
}
