#pragma once
// Process-wide settings the dtmpc program makes at start-up (not the
// library's business: they change the whole process).

namespace dtmpc::cli {

/// glibc allocator settings for repeated solves: raises the mmap and trim
/// thresholds (64 MiB / 256 MiB, top pad 64 MiB) so MUMPS' per-factorization
/// workspace is reused from the heap instead of being mapped and unmapped
/// (page faults) on every call; measured ~30 % less time inside MUMPS on
/// N = 60, M = 2 (docs/solvers.md). It only changes when memory returns to
/// the OS, never results. Returns false when the C library rejected a setting.
bool tune_allocator_for_repeated_solves();

}  // namespace dtmpc::cli
