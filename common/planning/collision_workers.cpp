#include <phri/planning/collision_workers.hpp>

namespace phri {

CollisionWorkers::CollisionWorkers(CollisionChecker& main, const Scene& scene, int threads) : pool_(threads) {
  checkers_.push_back(&main);
  for (int t = 1; t < threads; ++t) {
    copies_.push_back(std::make_unique<CollisionChecker>(main.robot(), scene, main.options()));
    checkers_.push_back(copies_.back().get());
  }
}

void CollisionWorkers::run(int count,
                           const std::function<void(CollisionChecker& checker, int thread, int index)>& body) {
  pool_.run(count, [&](int thread, int index) { body(*checkers_[thread], thread, index); });
}

}  // namespace phri
