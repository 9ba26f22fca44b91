#pragma once
/// @file
/// One page's frames waiting to be written to its WebSocket, bounded: when a slow page lets
/// `capacity` frames pile up, the oldest goes (the LCM loop never waits for a page). Not
/// thread-safe; WebServer guards it.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

namespace phri::viz {

using Frame = std::shared_ptr<const std::string>;  // shared by every page it goes to

class ClientQueue {
 public:
  explicit ClientQueue(size_t capacity);
  /// Appends `frame`; returns true when the oldest frame was dropped to make room.
  bool push(Frame frame);
  /// The oldest frame, removed; nullptr when empty.
  Frame pop();
  void clear() { frames_.clear(); }
  size_t size() const { return frames_.size(); }
  size_t capacity() const { return capacity_; }
  int64_t dropped() const { return dropped_; }

 private:
  size_t capacity_;
  std::deque<Frame> frames_;
  int64_t dropped_ = 0;
};

}  // namespace phri::viz
