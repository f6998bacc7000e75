#include "compositor/local_communicator.h"

#include <condition_variable>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <tuple>

#include "core/check.h"

namespace sw::compositor {

namespace {
constexpr int kTagBroadcast = -1;
}  // namespace

struct LocalGroup::Shared {
  int size = 0;
  std::chrono::milliseconds timeout{0};
  std::mutex mutex;
  std::condition_variable arrived;
  std::map<std::tuple<int, int, int>, std::deque<std::vector<uint8_t>>> mailboxes;  // src,dst,tag

  void post(int source, int dest, int tag, std::vector<uint8_t> bytes) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      mailboxes[{source, dest, tag}].push_back(std::move(bytes));
    }
    arrived.notify_all();
  }
  std::vector<uint8_t> take(int source, int dest, int tag) {
    std::unique_lock<std::mutex> lock(mutex);
    auto& box = mailboxes[{source, dest, tag}];
    const bool got = arrived.wait_for(lock, timeout, [&] { return !box.empty(); });
    if (!got)
      detail::checkFailed(__FILE__, __LINE__,
                          "LocalGroup: rank " + std::to_string(dest) + " waited too long for tag " +
                              std::to_string(tag) + " from rank " + std::to_string(source));
    std::vector<uint8_t> bytes = std::move(box.front());
    box.pop_front();
    return bytes;
  }
};

namespace {

class LocalCommunicator final : public GroupCommunicator {
 public:
  LocalCommunicator(std::shared_ptr<LocalGroup::Shared> shared, int rank)
      : mShared(std::move(shared)), mRank(rank) {}
  int rank() const override { return mRank; }
  int size() const override { return mShared->size; }
  void broadcast(std::vector<uint8_t>& bytes) override {
    if (mRank == 0) {
      for (int r = 1; r < mShared->size; ++r) mShared->post(0, r, kTagBroadcast, bytes);
    } else {
      bytes = mShared->take(0, mRank, kTagBroadcast);
    }
  }
  void send(int dest, int tag, const void* data, size_t bytes) override {
    SW_CHECK(dest >= 0 && dest < mShared->size && dest != mRank);
    const auto* p = static_cast<const uint8_t*>(data);
    mShared->post(mRank, dest, tag, std::vector<uint8_t>(p, p + bytes));
  }
  void receive(int source, int tag, void* data, size_t bytes) override {
    SW_CHECK(source >= 0 && source < mShared->size && source != mRank);
    const std::vector<uint8_t> got = mShared->take(source, mRank, tag);
    SW_CHECK_EQ(got.size(), bytes);
    if (bytes > 0) std::memcpy(data, got.data(), bytes);
  }
  [[noreturn]] void abort(const std::string& why) override {
    detail::checkFailed(__FILE__, __LINE__, "LocalGroup abort: " + why);
  }

 private:
  std::shared_ptr<LocalGroup::Shared> mShared;
  int mRank;
};

}  // namespace

LocalGroup::LocalGroup(int size, std::chrono::milliseconds timeout)
    : mShared(std::make_shared<Shared>()) {
  SW_CHECK(size > 0);
  mShared->size = size;
  mShared->timeout = timeout;
  for (int r = 0; r < size; ++r) mRanks.push_back(std::make_unique<LocalCommunicator>(mShared, r));
}

LocalGroup::~LocalGroup() = default;

GroupCommunicator& LocalGroup::rank(int r) {
  SW_CHECK(r >= 0 && r < size());
  return *mRanks[static_cast<size_t>(r)];
}

int LocalGroup::size() const { return mShared->size; }

}  // namespace sw::compositor
