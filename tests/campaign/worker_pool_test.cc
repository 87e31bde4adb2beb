// Jobs in worker processes (campaign/worker_pool.h): exit codes, an
// exception, a crash and a hang reach the parent as how the worker ended,
// and the other jobs run on.

#include "dtmpc/campaign/worker_pool.h"

#include <csignal>
#include <map>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include <unistd.h>

namespace dtmpc {
namespace {

TEST(WorkerPool, EveryJobEndsAndTheParentLearnsHow) {
  std::map<std::size_t, WorkerEnd> ends;
  std::ostringstream progress;
  WorkerPoolOptions o;
  o.jobs = 2;
  o.timeout_s = 2.0;
  o.progress = &progress;
  run_in_workers(
      5,
      [](std::size_t i) -> int {
        switch (i) {
          case 0:
            return 0;
          case 1:
            return 7;
          case 2:
            throw std::runtime_error("refused");
          case 3:
            kill(getpid(), SIGKILL);
            return 0;
          default:
            pause();
            return 0;  // hangs until the time limit
        }
      },
      [&](std::size_t i, const WorkerEnd& end) {
        ends[i] = end;
        return i == 1 ? std::string("job 1 said 7\n") : std::string();
      },
      o);
  ASSERT_EQ(ends.size(), 5u);
  EXPECT_EQ(ends[0].kind, WorkerEnd::Kind::kExited);
  EXPECT_EQ(ends[0].code, 0);
  EXPECT_EQ(ends[1].code, 7);
  EXPECT_EQ(ends[2].kind, WorkerEnd::Kind::kExited);
  EXPECT_EQ(ends[2].code, 1);  // an exception
  EXPECT_EQ(ends[3].kind, WorkerEnd::Kind::kSignalled);
  EXPECT_EQ(ends[3].signal, SIGKILL);
  EXPECT_NE(ends[3].text().find("killed by signal 9"), std::string::npos) << ends[3].text();
  EXPECT_EQ(ends[4].kind, WorkerEnd::Kind::kTimedOut);
  EXPECT_GE(ends[4].wall_s, 1.5);
  EXPECT_NE(ends[4].text().find("timed out"), std::string::npos);
  EXPECT_NE(progress.str().find("job 1 said 7"), std::string::npos) << progress.str();
  EXPECT_NE(progress.str().find("5/5 100 %"), std::string::npos) << progress.str();
}

}  // namespace
}  // namespace dtmpc
