#pragma once
// A compositor group of threads in one process: LocalGroup(n) makes n communicators that
// pass messages through shared mailboxes. Used by the tests of the parallel compositor and
// of the server, so that "distributed equals serial" is checked without mpirun; the MPI
// tests then check the same with real processes.

#include <chrono>
#include <memory>
#include <vector>

#include "compositor/group_communicator.h"

namespace sw::compositor {

class LocalGroup {
 public:
  // A receive that waits longer than `timeout` is reported as a bug (SW_CHECK): in a test a
  // lost message must fail, not hang.
  explicit LocalGroup(int size, std::chrono::milliseconds timeout = std::chrono::seconds(60));
  ~LocalGroup();
  GroupCommunicator& rank(int r);
  int size() const;

  struct Shared;

 private:
  std::shared_ptr<Shared> mShared;
  std::vector<std::unique_ptr<GroupCommunicator>> mRanks;
};

}  // namespace sw::compositor
