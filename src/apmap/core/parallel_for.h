// The one way apmap runs work on several threads: a ThreadPool whose Run(count, task) calls
// task(k) once for every k in [0, count) on the calling thread and on up to threads − 1
// helpers, and returns when every call has returned; ParallelFor does the same with a
// pool of its own.
//
// Items are claimed one at a time (dynamic assignment), so a helper the OS does not schedule
// just leaves its share to the others, and a task that writes only its own result slot gives
// a result that does not depend on which thread ran which item. Helpers are started at the
// first Run with more than one item (at most count − 1 of them) and reused by later Runs; if
// the system cannot start a thread the others go on without it. The first exception a task
// throws (e.g. bad_alloc) stops the items not yet claimed and is rethrown on the calling
// thread once every claimed item has returned (an exception unwinding past a joinable
// std::thread would terminate the program).
// Header-only: link Threads::Threads where it is used.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

namespace apmap {

class ThreadPool {
 public:
  // on_helper_exit runs on each helper thread just before it ends (e.g. to hand a
  // thread_local counter to the caller); it must not throw.
  explicit ThreadPool(int threads, std::function<void()> on_helper_exit = {})
      : threads_(std::max(threads, 1)), on_helper_exit_(std::move(on_helper_exit)) {}
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    work_cv_.notify_all();
    for (std::thread& t : helpers_) t.join();
  }

  int threads() const { return threads_; }
  // Threads that took part so far: the caller and the helpers started.
  int started() const { return 1 + static_cast<int>(helpers_.size()); }

  template <class Task>
  void Run(std::size_t count, const Task& task) {
    RunErased(
        count, [](const void* t, std::size_t k) { (*static_cast<const Task*>(t))(k); }, &task);
  }

 private:
  using Call = void (*)(const void*, std::size_t);

  void RunErased(std::size_t count, Call call, const void* task) {
    StartHelpers(std::min(static_cast<std::size_t>(threads_ - 1), count > 0 ? count - 1 : 0));
    {
      std::lock_guard lock(mutex_);
      call_ = call;
      task_ = task;
      count_ = count;
      failure_ = nullptr;
      next_.store(0, std::memory_order_relaxed);
      open_ = !helpers_.empty() && count > 1;
      ++generation_;
    }
    if (open_) work_cv_.notify_all();
    Work(call, task, count);
    std::unique_lock lock(mutex_);
    open_ = false;
    done_cv_.wait(lock, [this] { return active_ == 0; });
    if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
  }

  void StartHelpers(std::size_t wanted) {
    while (helpers_.size() < wanted) {
      try {
        helpers_.emplace_back([this] { Help(); });
      } catch (const std::system_error&) {
        break;  // no more threads available: carry on with those there are
      }
    }
  }

  void Work(Call call, const void* task, std::size_t count) {
    try {
      for (std::size_t k; (k = next_.fetch_add(1, std::memory_order_relaxed)) < count;) {
        call(task, k);
      }
    } catch (...) {
      next_.store(count, std::memory_order_relaxed);
      std::lock_guard lock(mutex_);
      if (!failure_) failure_ = std::current_exception();
    }
  }

  void Help() {
    unsigned long long seen = 0;
    std::unique_lock lock(mutex_);
    for (;;) {
      work_cv_.wait(lock, [&] { return stop_ || (open_ && generation_ != seen); });
      if (stop_) break;
      seen = generation_;
      ++active_;
      const Call call = call_;
      const void* const task = task_;
      const std::size_t count = count_;
      lock.unlock();
      Work(call, task, count);
      lock.lock();
      if (--active_ == 0) done_cv_.notify_one();
    }
    lock.unlock();
    if (on_helper_exit_) on_helper_exit_();
  }

  const int threads_;
  const std::function<void()> on_helper_exit_;
  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable work_cv_, done_cv_;
  // The current job; guarded by mutex_, except next_ (the next unclaimed item).
  Call call_ = nullptr;
  const void* task_ = nullptr;
  std::size_t count_ = 0;
  std::atomic<std::size_t> next_{0};
  std::exception_ptr failure_;
  unsigned long long generation_ = 0;
  bool open_ = false;  // helpers may join the current job
  int active_ = 0;     // helpers that joined it and are not done
  bool stop_ = false;
};

// fn(k) for every k in [0, count) on up to `threads` threads (a pool of its own; see above).
template <class Fn>
void ParallelFor(std::size_t count, int threads, const Fn& fn) {
  ThreadPool pool(threads);
  pool.Run(count, fn);
}

}  // namespace apmap
