// The dmumps_c interposer (mumps_interposer.h): counts, node amalgamation
// with its flops guard, trace.

#include "mumps_interposer.h"

#include <chrono>
#include <cstdio>

#include <dlfcn.h>
#include <dmumps_c.h>

namespace dtmpc::internal {
namespace {

using DmumpsFn = void (*)(DMUMPS_STRUC_C*);

struct EntryPoint {
  DmumpsFn fn = nullptr;
  std::string error;  ///< why fn is null
};

const EntryPoint& real_entry_point() {
  static const EntryPoint entry = [] {
    EntryPoint e;
    dlerror();
    e.fn = reinterpret_cast<DmumpsFn>(dlsym(RTLD_NEXT, "dmumps_c"));
    if (e.fn == nullptr) {
      const char* why = dlerror();
      e.error = std::string("cannot find MUMPS (dmumps_c) behind dtmpc's interposer: ") +
                (why != nullptr ? why : "no further definition of the symbol");
    }
    return e;
  }();
  return entry;
}

// Node amalgamation (MUMPS KEEP(1), "NEMIN"; MUMPS 5.5's default is 5).
// dtmpc's KKT systems (multiple shooting, ~2300 rows) give elimination trees
// of ~700 nodes with 2-4 pivots each, and a MUMPS factorization or solve
// costs a few thousand instructions per node on top of the arithmetic
// (assembly, stack management, pool and load bookkeeping, one BLAS call per
// node): at the default, per-node work is ~2/3 of the factorization and most
// of the solve. With 20 (IpoptOptions::mumps_node_amalgamation) the tree
// shrinks to ~250 nodes: -24 % instructions per factorization, -53 % per
// solve on s_shape_two_groups (docs/solvers.md has the sweep). Larger values
// are unstable: from ~24 on the amalgamation can cascade into a few dense
// fronts (1000x the flops), hence the guard in analyse(): an amalgamated
// analysis whose estimated elimination flops (RINFOG(1)) exceed this
// multiple of the last analysis with MUMPS' default for the same matrix size
// is redone with the default. Normal ratios are 1.5-2.5x; a cascade is 100x
// and more.
constexpr double kAmalgamationFlopsGuard = 4.0;

thread_local MumpsTuning g_tuning;
thread_local MumpsCounts g_counts;
thread_local bool g_seen = false;

// Estimated flops of the last default-amalgamation analysis, per matrix size.
struct DefaultAnalysis {
  int n = -1;
  int nz = -1;
  double flops = 0.0;
};
thread_local DefaultAnalysis g_default_analysis;

void call_real(DMUMPS_STRUC_C* id) {
  const EntryPoint& real = real_entry_point();
  if (real.fn == nullptr) {
    // Unreachable through IpoptSolver, which checks mumps_entry_point_error()
    // first; report a MUMPS error (INFO(1) < 0) rather than crash.
    id->info[0] = id->infog[0] = -999;
    return;
  }
  real.fn(id);
}

// Job 1 with the tuned amalgamation. The first analysis of a matrix size also
// runs with MUMPS' default to get the reference for the guard; afterwards the
// default analysis only runs again when the guard trips. Ipopt sees one
// analysis either way (INFO, INFOG, KEEP as MUMPS returned them for the one
// it keeps).
void analyse(DMUMPS_STRUC_C* id) {
  const int wanted = g_tuning.node_amalgamation;
  const int mumps_default = id->keep[0];
  if (wanted <= 0 || wanted == mumps_default) {
    call_real(id);
    return;
  }
  DefaultAnalysis& ref = g_default_analysis;
  const auto run_default = [&] {
    id->keep[0] = mumps_default;
    call_real(id);
    if (id->info[0] >= 0) ref = DefaultAnalysis{id->n, id->nz, id->rinfog[0]};
  };
  if (ref.n != id->n || ref.nz != id->nz) {
    run_default();
    if (id->info[0] < 0) return;
  }
  id->keep[0] = wanted;
  call_real(id);
  if (id->info[0] < 0 || id->rinfog[0] > kAmalgamationFlopsGuard * ref.flops) {
    if (g_tuning.trace) {
      std::fprintf(stderr,
                   "mumps node amalgamation %d rejected: info %d flops %.3g, default %.3g\n",
                   wanted, id->info[0], id->rinfog[0], ref.flops);
    }
    ++g_counts.amalgamation_rejections;
    run_default();
  }
}

void count(int job) {
  switch (job) {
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
}

}  // namespace

void set_mumps_tuning(const MumpsTuning& tuning) { g_tuning = tuning; }
MumpsCounts mumps_counts() { return g_counts; }
void reset_mumps_counts() { g_counts = MumpsCounts{}; }
bool mumps_interposed() { return g_seen; }
std::string mumps_entry_point_error() { return real_entry_point().error; }

}  // namespace dtmpc::internal

extern "C" void dmumps_c(DMUMPS_STRUC_C* id) {
  using namespace dtmpc::internal;
  g_seen = true;
  count(id->job);
  const auto t0 = std::chrono::steady_clock::now();
  if (id->job == 1) {
    analyse(id);
    if (id->info[0] >= 0) g_counts.node_amalgamation = id->keep[0];
  } else {
    call_real(id);
  }
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  g_counts.seconds += dt;
  // The trace: job, order, nonzeros, entries in the factors INFOG(9),
  // elimination flops RINFOG(3), nodes in the elimination tree KEEP(28),
  // amalgamation KEEP(1), wall time.
  if (g_tuning.trace) {
    std::fprintf(
        stderr, "mumps job %d n %d nz %d factors %d flops %.3g nodes %d nemin %d: %.3f ms\n",
        id->job, id->n, id->nz, id->infog[8], id->rinfog[2], id->keep[27], id->keep[0], dt * 1e3);
  }
}
