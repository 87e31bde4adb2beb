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

// Node amalgamation for the analysis (MUMPS KEEP(1), "NEMIN"; MUMPS 5.5's
// default is 5, and Ipopt 3.11 exposes no option for it). dtmpc's KKT systems
// (multiple shooting, ~2300 rows) give elimination trees of ~700 nodes with
// 2-4 pivots each, and a MUMPS factorization or solve costs a few thousand
// instructions per node on top of the arithmetic (assembly, stack management,
// pool and load bookkeeping, one BLAS call per node): at the default, per-node
// work is ~2/3 of the factorization and most of the solve. With 20 the tree
// shrinks to ~250 nodes: -24 % instructions per factorization, -53 % per solve
// on s_shape_two_groups (docs/solvers.md has the sweep). Larger values are
// unstable: from ~24 on the amalgamation can cascade into a few dense fronts
// (1000x the flops), hence the guard in analyse(). DTMPC_MUMPS_NEMIN=N
// overrides the value; N <= 0 keeps MUMPS's own.
constexpr int kNemin = 20;
// An amalgamated analysis whose estimated elimination flops (RINFOG(1)) exceed
// this multiple of the last analysis with MUMPS's default for the same matrix
// size is redone with the default. Normal ratios are 1.5-2.5x; a cascade is
// 100x and more.
constexpr double kNeminFlopsGuard = 4.0;

bool tracing() {
  static const bool trace = std::getenv("DTMPC_MUMPS_TRACE") != nullptr;
  return trace;
}

int nemin() {
  static const int value = [] {
    const char* env = std::getenv("DTMPC_MUMPS_NEMIN");
    return env != nullptr ? std::atoi(env) : kNemin;
  }();
  return value;
}

// Estimated flops of the last default-amalgamation analysis, per matrix size.
struct NeminReference {
  int n = -1;
  int nz = -1;
  double flops = 0.0;
};
thread_local NeminReference g_nemin_reference;

// Job 1 with the amalgamation above. The first analysis of a matrix size also
// runs with MUMPS's default to get the reference for the guard; afterwards the
// default analysis only runs again when the guard trips. Ipopt sees one
// analysis either way (INFO, INFOG, KEEP as MUMPS returned them for the one
// it keeps).
void analyse(DMUMPS_STRUC_C* id) {
  const int wanted = nemin();
  const int mumps_default = id->keep[0];
  if (wanted <= 0 || wanted == mumps_default) {
    real_dmumps()(id);
    return;
  }
  NeminReference& ref = g_nemin_reference;
  const auto run_default = [&] {
    id->keep[0] = mumps_default;
    real_dmumps()(id);
    if (id->info[0] >= 0) ref = NeminReference{id->n, id->nz, id->rinfog[0]};
  };
  if (ref.n != id->n || ref.nz != id->nz) {
    run_default();
    if (id->info[0] < 0) return;
  }
  id->keep[0] = wanted;
  real_dmumps()(id);
  if (id->info[0] < 0 || id->rinfog[0] > kNeminFlopsGuard * ref.flops) {
    if (tracing()) {
      std::fprintf(stderr, "mumps nemin %d rejected: info %d flops %.3g, reference %.3g\n", wanted,
                   id->info[0], id->rinfog[0], ref.flops);
    }
    run_default();
  }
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
  if (id->job == 1) {
    analyse(id);
  } else {
    real_dmumps()(id);
  }
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  g_counts.seconds += dt;
  // DTMPC_MUMPS_TRACE=1 prints every MUMPS call (job, order, nonzeros, entries
  // in the factors INFOG(9), elimination flops RINFOG(3), nodes in the
  // elimination tree KEEP(28), amalgamation KEEP(1), wall time).
  if (tracing()) {
    std::fprintf(
        stderr, "mumps job %d n %d nz %d factors %d flops %.3g nodes %d nemin %d: %.3f ms\n",
        id->job, id->n, id->nz, id->infog[8], id->rinfog[2], id->keep[27], id->keep[0], dt * 1e3);
  }
}
