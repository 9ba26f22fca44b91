#include <phri/util/parallel_for.hpp>

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include <phri/util/error.hpp>

namespace phri {

struct ParallelFor::Shared {
  std::mutex mutex;
  std::condition_variable start, done;
  long generation = 0;  // bumped by every run(); a worker joins each generation once
  bool quit = false;
  int busy = 0;         // workers still inside the current run
  const std::function<void(int, int)>* body = nullptr;
  int count = 0;
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::vector<std::thread> workers;

  // Takes iterations until none are left (or one threw).
  void work(int thread) {
    for (int i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
      try {
        (*body)(thread, i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next.store(count);
      }
    }
  }

  void workerLoop(int thread) {
    long seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        start.wait(lock, [&] { return quit || generation != seen; });
        if (quit) return;
        seen = generation;
      }
      work(thread);
      std::lock_guard<std::mutex> lock(mutex);
      if (--busy == 0) done.notify_one();
    }
  }
};

ParallelFor::ParallelFor(int threads) : threads_(threads), shared_(std::make_unique<Shared>()) {
  PHRI_EXPECT(threads >= 1, "ParallelFor needs at least one thread");
  for (int t = 1; t < threads; ++t) shared_->workers.emplace_back([s = shared_.get(), t] { s->workerLoop(t); });
}

ParallelFor::~ParallelFor() {
  {
    std::lock_guard<std::mutex> lock(shared_->mutex);
    shared_->quit = true;
  }
  shared_->start.notify_all();
  for (std::thread& worker : shared_->workers) worker.join();
}

void ParallelFor::run(int count, const std::function<void(int thread, int index)>& body) {
  Shared& s = *shared_;
  if (count <= 0) return;
  if (threads_ == 1 || count == 1) {
    for (int i = 0; i < count; ++i) body(0, i);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.body = &body;
    s.count = count;
    s.next.store(0);
    s.error = nullptr;
    s.busy = static_cast<int>(s.workers.size());
    ++s.generation;
  }
  s.start.notify_all();
  s.work(0);
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(s.mutex);
    s.done.wait(lock, [&] { return s.busy == 0; });
    s.body = nullptr;
    error = s.error;
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace phri
