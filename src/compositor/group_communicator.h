#pragma once
// The few collective operations a compositor group needs, behind an interface so that the
// parallel compositor runs and is tested without mpirun: MpiCommunicator (the only library
// code with <mpi.h>) in sw-compositor, LocalCommunicator (threads of one process) in tests.
//
// Rank 0 is the group's root: it holds the pipe's socket, receives every section and sends
// the reply. Messages are byte ranges between ranks of one job, which runs one build of
// shearwall on machines of one architecture, so plain structs travel as their bytes.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sw::compositor {

// Tags of point-to-point messages inside a group (nothing crosses groups).
enum GroupTag : int {
  kTagSectionRows = 1,  // a rank's composited rows, straight into the root's image
  kTagSectionBlob = 2,  // a rank's encoded section: size, then bytes
  kTagRankReport = 3,   // a rank's timings and per-row costs: size, then bytes
};

class GroupCommunicator {
 public:
  virtual ~GroupCommunicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // The root's bytes to every rank of the group; on the others `bytes` is replaced.
  virtual void broadcast(std::vector<uint8_t>& bytes) = 0;
  // Exactly `bytes` bytes; a receive of a different size than was sent is a bug.
  virtual void send(int dest, int tag, const void* data, size_t bytes) = 0;
  virtual void receive(int source, int tag, void* data, size_t bytes) = 0;
  // Ends the whole job (MPI_Abort) after a fatal error on one rank, so no rank is left
  // waiting in a collective (docs/architecture.md, "Errors").
  [[noreturn]] virtual void abort(const std::string& why) = 0;

  // A byte string of a size the receiver does not know: its length, then its bytes.
  void sendBlob(int dest, int tag, const std::vector<uint8_t>& bytes);
  // Into `bytes` (its capacity reused, so a frame loop allocates nothing after its largest
  // frame); `maxBytes` bounds what the receiver allocates.
  void receiveBlob(int source, int tag, size_t maxBytes, std::vector<uint8_t>& bytes);
};

}  // namespace sw::compositor
