#pragma once
// Counts the calls Ipopt makes into MUMPS (dmumps_c), by job: factorizations
// (job 2) and solves (job 3) are the KKT-system work per iteration.
//
// mumps_counter.cc defines dmumps_c in the dtmpc binary; the dynamic linker
// binds libipopt's reference to it, and it forwards every call to the real
// MUMPS entry point found with dlsym(RTLD_NEXT). The counters are per thread.

namespace dtmpc::internal {

struct MumpsCounts {
  int analyses = 0;        ///< job 1 (symbolic)
  int factorizations = 0;  ///< job 2 (numeric; includes inertia-correction retries)
  int solves = 0;          ///< job 3
  double seconds = 0.0;    ///< wall time inside MUMPS (all jobs)
};

/// Counts since the last reset on this thread; `available` is false when the
/// interposer is not the MUMPS entry point Ipopt calls.
MumpsCounts mumps_counts();
void reset_mumps_counts();
bool mumps_counting_available();

}  // namespace dtmpc::internal
