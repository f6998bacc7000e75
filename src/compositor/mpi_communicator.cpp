#include "compositor/mpi_communicator.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "core/check.h"

namespace sw::compositor {

namespace {
constexpr size_t kPiece = size_t{1} << 30;

MPI_Comm commOf(void* handle) { return *static_cast<MPI_Comm*>(handle); }

// Waits for a request without occupying a core: MPI's blocking calls busy-poll, which on a
// machine with more ranks than cores (a 2-core desktop running 4 ranks, or 8 pipes' groups)
// takes the CPU from the ranks that are compositing. After a short spin (the usual case: the
// data is nearly there) the wait sleeps, backing off to 200 us, which costs a frame at most
// that much latency.
void waitPolitely(MPI_Request& request, const char* call, MPI_Status* status = MPI_STATUS_IGNORE) {
  int done = 0;
  for (int spin = 0; spin < 64 && !done; ++spin) checkMpi(MPI_Test(&request, &done, status), call);
  std::chrono::microseconds pause(5);
  while (!done) {
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(200));
    checkMpi(MPI_Test(&request, &done, status), call);
  }
}
}  // namespace

void checkMpi(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING] = {};
  int length = 0;
  MPI_Error_string(code, text, &length);
  std::fprintf(stderr, "sw-compositor: %s failed: %s\n", call, text);
  MPI_Abort(MPI_COMM_WORLD, 2);
  std::abort();
}

MpiCommunicator::MpiCommunicator(void* communicator) : mCommunicator(communicator) {
  checkMpi(MPI_Comm_set_errhandler(commOf(mCommunicator), MPI_ERRORS_RETURN),
           "MPI_Comm_set_errhandler");
  checkMpi(MPI_Comm_rank(commOf(mCommunicator), &mRank), "MPI_Comm_rank");
  checkMpi(MPI_Comm_size(commOf(mCommunicator), &mSize), "MPI_Comm_size");
}

void MpiCommunicator::broadcast(std::vector<uint8_t>& bytes) {
  uint64_t size = bytes.size();
  MPI_Request request;
  checkMpi(MPI_Ibcast(&size, 1, MPI_UINT64_T, 0, commOf(mCommunicator), &request), "MPI_Ibcast");
  waitPolitely(request, "MPI_Ibcast");
  if (mRank != 0) bytes.resize(static_cast<size_t>(size));
  for (size_t at = 0; at < bytes.size(); at += kPiece) {
    const int count = static_cast<int>(std::min(kPiece, bytes.size() - at));
    checkMpi(MPI_Ibcast(bytes.data() + at, count, MPI_BYTE, 0, commOf(mCommunicator), &request),
             "MPI_Ibcast");
    waitPolitely(request, "MPI_Ibcast");
  }
}

void MpiCommunicator::send(int dest, int tag, const void* data, size_t bytes) {
  const auto* p = static_cast<const uint8_t*>(data);
  size_t at = 0;
  do {
    const int count = static_cast<int>(std::min(kPiece, bytes - at));
    MPI_Request request;
    checkMpi(MPI_Isend(p + at, count, MPI_BYTE, dest, tag, commOf(mCommunicator), &request),
             "MPI_Isend");
    waitPolitely(request, "MPI_Isend");
    at += static_cast<size_t>(count);
  } while (at < bytes);
}

void MpiCommunicator::receive(int source, int tag, void* data, size_t bytes) {
  auto* p = static_cast<uint8_t*>(data);
  size_t at = 0;
  do {
    const int count = static_cast<int>(std::min(kPiece, bytes - at));
    MPI_Request request;
    checkMpi(MPI_Irecv(p + at, count, MPI_BYTE, source, tag, commOf(mCommunicator), &request),
             "MPI_Irecv");
    // The size was agreed before (a blob's length precedes it), so the count is exact.
    MPI_Status status;
    waitPolitely(request, "MPI_Irecv", &status);
    int got = 0;
    MPI_Get_count(&status, MPI_BYTE, &got);
    SW_CHECK_EQ(got, count);
    at += static_cast<size_t>(count);
  } while (at < bytes);
}

void MpiCommunicator::abort(const std::string& why) {
  std::fprintf(stderr, "sw-compositor: rank %d of its group: %s\n", mRank, why.c_str());
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();
}

}  // namespace sw::compositor
