#include "sw-display/group_rejoin.h"

#include <chrono>
#include <thread>

#include "core/error.h"

namespace sw::display {

GroupRejoin::GroupRejoin(std::vector<net::TcpListener*> listeners, std::vector<int> groupOfPipe,
                         const net::SessionToken& token,
                         std::vector<std::unique_ptr<net::MpiJob>>& jobs, StartGroup start,
                         PrepareLink prepare, RejoinSettings settings,
                         std::vector<std::string> handStartLines)
    : mListeners(std::move(listeners)),
      mGroupOfPipe(std::move(groupOfPipe)),
      mToken(token),
      mJobs(jobs),
      mStart(std::move(start)),
      mPrepare(std::move(prepare)),
      mSettings(settings),
      mRestarts(jobs.size(), 0),
      mGeneration(jobs.size(), 0),
      mPipeGeneration(mGroupOfPipe.size(), 0),
      mHandStartLines(std::move(handStartLines)),
      mHandAnnounced(mHandStartLines.size(), false) {
  for (size_t g = 0; g < jobs.size(); ++g) mGroupMutex.push_back(std::make_unique<std::mutex>());
}

bool GroupRejoin::restartIfEnded(int group, size_t pipe, std::string& note) {
  std::unique_ptr<net::MpiJob>& job = mJobs[static_cast<size_t>(group)];
  // The pipe lost the job it was connected to: that job is broken, and ends (Open MPI ends a
  // job that lost a rank) or is ended. A job started since is coming up: the pipe waits for
  // it to dial in, unless it has ended too.
  const bool lostThisJob = mPipeGeneration[pipe] == mGeneration[static_cast<size_t>(group)];
  std::optional<int> status = job->wait(lostThisJob ? mSettings.jobEndTimeoutMs : 0);
  if (!status && !lostThisJob) return true;
  if (!status) {
    job->kill();
    status = job->wait(0);
  }
  int& restarts = mRestarts[static_cast<size_t>(group)];
  const std::string name = "compositor group " + std::to_string(group);
  if (restarts >= mSettings.maxRestarts) {
    note = name + " ended (status " + std::to_string(*status) + ") and was restarted " +
           std::to_string(restarts) + " times already; given up";
    return false;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(250 << restarts));
  ++restarts;
  std::fprintf(stderr, "sw-display: %s ended (status %d); restarting it (%d of %d)\n", name.c_str(),
               *status, restarts, mSettings.maxRestarts);
  try {
    job = mStart(group, restarts);
  } catch (const Error& e) {
    note = name + " could not be restarted: " + e.what();
    return false;
  }
  ++mGeneration[static_cast<size_t>(group)];
  return true;
}

void GroupRejoin::announceHandRestart(int group) {
  const size_t g = static_cast<size_t>(group);
  if (g >= mHandStartLines.size() || mHandAnnounced[g]) return;
  mHandAnnounced[g] = true;
  std::fprintf(stderr,
               "sw-display: compositor group %d is gone; waiting for it to be started again "
               "with:\n%s\n",
               group, mHandStartLines[g].c_str());
}

std::optional<net::CompositorConnection> GroupRejoin::rejoin(size_t pipe, std::string& note) {
  const int group = mGroupOfPipe[pipe];
  if (!mJobs.empty()) {
    const std::lock_guard<std::mutex> lock(*mGroupMutex[static_cast<size_t>(group)]);
    if (!restartIfEnded(group, pipe, note)) return std::nullopt;
  } else {
    const std::lock_guard<std::mutex> lock(mHandMutex);
    announceHandRestart(group);
  }
  net::ConnectionOptions options;
  options.handshakeTimeoutMs = mSettings.acceptTimeoutMs;
  try {
    net::CompositorConnection link =
        net::CompositorConnection::accept(*mListeners[pipe], mToken, options);
    mPrepare(link);
    if (!mJobs.empty()) {
      const std::lock_guard<std::mutex> lock(*mGroupMutex[static_cast<size_t>(group)]);
      mPipeGeneration[pipe] = mGeneration[static_cast<size_t>(group)];
    } else if (static_cast<size_t>(group) < mHandAnnounced.size()) {
      const std::lock_guard<std::mutex> lock(mHandMutex);
      mHandAnnounced[static_cast<size_t>(group)] = false;  // a later loss says it again
    }
    note = "rejoined: compositor group " + std::to_string(group) + " connected again";
    return link;
  } catch (const Error& e) {
    note = std::string("rejoining: ") + e.what();
    return std::nullopt;
  }
}

}  // namespace sw::display
