#pragma once
/// @file
/// Collision checks spread over threads: the post-check's segments are independent, and the
/// other services of the graph wait while a replan runs, so a second core shortens the way
/// from a push to the arm.

#include <functional>
#include <memory>
#include <vector>

#include <phri/planning/collision.hpp>
#include <phri/util/parallel_for.hpp>

namespace phri {

/// Threads (ParallelFor) with one CollisionChecker each, since a checker is not thread-safe:
/// thread 0 is the caller's and uses the planner's own checker, the others copies of it built
/// from the same robot, scene and options. Every checker gives the same distances, so how the
/// segments fall to threads changes nothing but the time.
class CollisionWorkers {
 public:
  /// `threads` ≥ 1; `main` (thread 0's) must outlive this.
  CollisionWorkers(CollisionChecker& main, const Scene& scene, int threads);

  int threads() const { return pool_.threads(); }
  /// Calls body(checker, thread, i) for every i in [0, count) (ParallelFor::run); `checker`
  /// is that thread's.
  void run(int count, const std::function<void(CollisionChecker& checker, int thread, int index)>& body);

 private:
  std::vector<CollisionChecker*> checkers_;
  std::vector<std::unique_ptr<CollisionChecker>> copies_;
  ParallelFor pool_;
};

}  // namespace phri
