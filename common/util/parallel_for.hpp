#pragma once
/// @file
/// A loop whose iterations run on a fixed set of threads that live as long as the pool, so a
/// loop of a millisecond does not pay for starting threads each time it runs.

#include <functional>
#include <memory>

namespace phri {

/// Runs `body(thread, i)` for every i in [0, count) on `threads` threads: the caller's (thread
/// 0) and `threads − 1` workers started once. Iterations are handed out in increasing order
/// from one counter, so a thread that is done takes the next. `thread` lets the body use that
/// thread's own copy of state that is not thread-safe. With one thread the loop runs on the
/// caller alone.
/// `run` is not reentrant and is called from one thread at a time.
class ParallelFor {
 public:
  /// `threads` ≥ 1.
  explicit ParallelFor(int threads);
  ~ParallelFor();
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  int threads() const { return threads_; }

  /// Returns when every iteration has returned. An exception thrown by `body` stops the
  /// handing out of iterations and is rethrown here (the first one, if several threw).
  void run(int count, const std::function<void(int thread, int index)>& body);

 private:
  struct Shared;
  int threads_;
  std::unique_ptr<Shared> shared_;
};

}  // namespace phri
