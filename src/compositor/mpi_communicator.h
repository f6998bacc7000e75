#pragma once
// GroupCommunicator over an MPI communicator (one pipe's group of compositors, split from
// MPI_COMM_WORLD by sw-compositor). The only library source with <mpi.h> (besides it, only
// tools/sw-compositor/main.cpp includes it, to initialise MPI and split the world into
// groups); its own library target (sw_compositor_mpi), so no other library links MPI. MPI
// counts are int: transfers are cut into pieces of at most 1 GiB.

#include "compositor/group_communicator.h"

namespace sw::compositor {

class MpiCommunicator final : public GroupCommunicator {
 public:
  // `communicator` is an MPI_Comm passed as its handle type erased to a pointer-sized value,
  // so that this header does not include <mpi.h>. Not owned.
  explicit MpiCommunicator(void* communicator);
  int rank() const override { return mRank; }
  int size() const override { return mSize; }
  void broadcast(std::vector<uint8_t>& bytes) override;
  void send(int dest, int tag, const void* data, size_t bytes) override;
  void receive(int source, int tag, void* data, size_t bytes) override;
  [[noreturn]] void abort(const std::string& why) override;

 private:
  void* mCommunicator;
  int mRank = 0, mSize = 1;
};

// The result of an MPI call: throws nothing; a failing call is fatal and aborts the job with
// the call's name and MPI's error string (MPI_ERRORS_RETURN is set on every communicator).
void checkMpi(int code, const char* call);

}  // namespace sw::compositor
