#include "net/hello_reader.h"

namespace sw::net {

HelloReader::HelloReader(int timeoutMs)
    : mTimeoutMs(timeoutMs), mDeadline(Clock::now() + std::chrono::milliseconds(timeoutMs)) {}

HelloReader::State HelloReader::failWith(std::string reason, bool tellPeer) {
  mState = State::kFailed;
  mReason = std::move(reason);
  mTellPeer = tellPeer;
  mPayload = {};
  return mState;
}

HelloReader::State HelloReader::read(TcpSocket& socket) {
  if (mState != State::kReading) return mState;
  std::string error;
  size_t got = 0;
  if (mHeaderBytes < kHeaderBytes) {
    const IoStatus s =
        socket.receiveAvailable(mHeader + mHeaderBytes, kHeaderBytes - mHeaderBytes, got, &error);
    mHeaderBytes += got;
    if (s == IoStatus::kClosed) return failWith("no hello: connection closed by peer", false);
    if (s != IoStatus::kOk) return failWith("no hello: receive: " + error, false);
    if (mHeaderBytes < kHeaderBytes) return mState;
  }
  if (!mHeaderChecked) {
    MessageHeader header;
    const ReceiveResult checked = decodeHeader(mHeader, header, {MessageType::kHello});
    if (!checked.ok()) return failWith(checked.reason, true);
    mHeaderChecked = true;
    mPayload.resize(header.length);  // at most maxPayload(kHello), checked just now
  }
  const IoStatus s = socket.receiveAvailable(mPayload.data() + mPayloadBytes,
                                             mPayload.size() - mPayloadBytes, got, &error);
  mPayloadBytes += got;
  if (s == IoStatus::kClosed) return failWith("hello truncated: connection closed", false);
  if (s != IoStatus::kOk) return failWith("no hello: receive: " + error, false);
  if (mPayloadBytes == mPayload.size()) mState = State::kDone;
  return mState;
}

HelloReader::State HelloReader::expireAt(Clock::time_point now) {
  if (mState != State::kReading || now < mDeadline) return mState;
  return failWith("no complete hello within " + std::to_string(mTimeoutMs) + " ms (" +
                      std::to_string(mHeaderBytes + mPayloadBytes) + " bytes arrived)",
                  false);
}

}  // namespace sw::net
