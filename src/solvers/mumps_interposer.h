#pragma once
// The dmumps_c interposer: dtmpc's own definition of MUMPS' C entry point,
// through which every call Ipopt makes into MUMPS passes. It
//   - counts the calls by job (analysis, factorization, solve) and the time
//     inside MUMPS, for SolveSummary::kkt_factorizations / kkt_solves /
//     linear_solver_time_s;
//   - sets MUMPS' node amalgamation KEEP(1) before each analysis
//     (IpoptOptions::mumps_node_amalgamation: Ipopt 3.11 has no option for
//     it), with a guard that redoes an analysis with MUMPS' default when the
//     amalgamated one would cost far more flops;
//   - optionally prints one line per call (IpoptOptions::mumps_trace).
// It forwards every call to the real entry point, found with
// dlsym(RTLD_NEXT, "dmumps_c"): the dynamic linker binds libipopt's
// reference to the definition in the dtmpc binary first.
//
// Settings and counters are per thread: an Ipopt solve runs on one thread,
// and concurrent solves on other threads do not see each other's.

#include <string>

namespace dtmpc::internal {

/// What the interposer applies to the MUMPS calls of the calling thread.
struct MumpsTuning {
  /// KEEP(1) ("NEMIN") set before each analysis; <= 0 keeps MUMPS' own value.
  int node_amalgamation = 20;
  bool trace = false;  ///< one line per call on stderr
};

struct MumpsCounts {
  int analyses = 0;        ///< job 1 (symbolic)
  int factorizations = 0;  ///< job 2 (numeric; includes inertia-correction retries)
  int solves = 0;          ///< job 3
  double seconds = 0.0;    ///< wall time inside MUMPS (all jobs)
  /// KEEP(1) of the last analysis kept (-1: no analysis yet).
  int node_amalgamation = -1;
  /// Analyses whose amalgamated form the flops guard rejected (redone with
  /// MUMPS' default).
  int amalgamation_rejections = 0;
};

/// Sets the tuning for this thread's later MUMPS calls.
void set_mumps_tuning(const MumpsTuning& tuning);
/// Counts since the last reset on this thread.
MumpsCounts mumps_counts();
void reset_mumps_counts();
/// Whether a MUMPS call of this thread has passed through the interposer
/// (false before the first call, or when Ipopt is bound to another dmumps_c:
/// then neither counts nor tuning apply).
bool mumps_interposed();
/// Empty when the real MUMPS entry point was found behind the interposer,
/// otherwise why not (the dynamic linker's message). Ipopt must not be run
/// when it is not empty: the interposer could not forward its calls.
std::string mumps_entry_point_error();

}  // namespace dtmpc::internal
