#include "compositor/group_communicator.h"

#include "core/check.h"

namespace sw::compositor {

void GroupCommunicator::sendBlob(int dest, int tag, const std::vector<uint8_t>& bytes) {
  const uint64_t size = bytes.size();
  send(dest, tag, &size, sizeof size);
  if (size > 0) send(dest, tag, bytes.data(), bytes.size());
}

void GroupCommunicator::receiveBlob(int source, int tag, size_t maxBytes,
                                    std::vector<uint8_t>& bytes) {
  uint64_t size = 0;
  receive(source, tag, &size, sizeof size);
  // Ranks of one job run the same code: a size beyond the bound is a bug, not bad input.
  SW_CHECK_LE(size, maxBytes);
  bytes.resize(static_cast<size_t>(size));
  if (size > 0) receive(source, tag, bytes.data(), bytes.size());
}

}  // namespace sw::compositor
