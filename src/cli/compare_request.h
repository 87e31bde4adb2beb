#pragma once
// dtmpc compare: the command line read into what to compare (CompareRequest of
// dtmpc/eval/compare.h). Every check that can fail runs here, before minutes of solving.

#include "dtmpc/eval/compare.h"

#include "args.h"

namespace dtmpc::cli {

/// Declares the options of `dtmpc compare` (the run options included).
void add_compare_options(ArgParser& p);

/// Reads a parsed `p` into a request. Throws UsageError naming the option
/// and the reason (unknown or unavailable backend, bad number, an empty
/// list, a horizon the OCP rejects, a --json directory that does not exist),
/// and the scenario loader's errors for the scenario and --set.
CompareRequest read_compare_request(const ArgParser& p, int argc, char** argv);

}  // namespace dtmpc::cli
