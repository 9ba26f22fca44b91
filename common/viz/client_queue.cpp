#include <phri/viz/client_queue.hpp>

#include <phri/util/error.hpp>

namespace phri::viz {

ClientQueue::ClientQueue(size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw InputError("client queue", "capacity must be at least 1");
}

bool ClientQueue::push(Frame frame) {
  frames_.push_back(std::move(frame));
  if (frames_.size() <= capacity_) return false;
  frames_.pop_front();
  ++dropped_;
  return true;
}

Frame ClientQueue::pop() {
  if (frames_.empty()) return nullptr;
  Frame front = std::move(frames_.front());
  frames_.pop_front();
  return front;
}

}  // namespace phri::viz
