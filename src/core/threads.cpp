#include "core/threads.hpp"

#include <algorithm>
#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#if STINR_OPENMP
#include <omp.h>
#endif

namespace stinr {

int cpu_threads() {
  static const int n = [] {
    if (const char* e = std::getenv("STINR_THREADS")) {
      const int v = std::atoi(e);
      if (v >= 1 && v <= 256) return v;
    }
    return std::max(1, int(std::thread::hardware_concurrency()));
  }();
  return n;
}

#if STINR_OPENMP
// The same chunks as the pool's, one per OpenMP thread (a static schedule); a nested call runs
// serially, as with the pool. An exception is caught inside the region (it may not cross it)
// and the first is rethrown after.
void parallel_for(size_t n, const std::function<void(size_t, size_t)>& body, size_t min_chunk) {
  if (n == 0) return;
  size_t chunks = std::min(size_t(cpu_threads()), (n + min_chunk - 1) / std::max<size_t>(1, min_chunk));
  if (chunks <= 1 || omp_in_parallel()) {
    body(0, n);
    return;
  }
  const size_t step = (n + chunks - 1) / chunks;
  chunks = (n + step - 1) / step;
  std::exception_ptr error;
#pragma omp parallel for schedule(static, 1) num_threads(int(chunks))
  for (long c = 0; c < long(chunks); ++c) {
    try {
      body(size_t(c) * step, std::min(n, size_t(c + 1) * step));
    } catch (...) {
#pragma omp critical(stinr_parallel_for_error)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
}
#else
namespace {

class Pool {
 public:
  explicit Pool(int n) {
    for (int i = 1; i < n; ++i) workers_.emplace_back([this, i] { loop(i); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lk(m_);
      stop_ = true;
    }
    cv_.notify_all();
    for (auto& t : workers_) t.join();
  }
  int size() const { return int(workers_.size()) + 1; }

  void run(int chunks, const std::function<void(int)>& job) {
    std::unique_lock<std::mutex> run_lk(run_m_);  // one parallel region at a time
    {
      std::lock_guard<std::mutex> lk(m_);
      job_ = &job;
      chunks_ = chunks;
      next_ = 0;
      pending_ = chunks;
      error_ = nullptr;
      ++generation_;
    }
    cv_.notify_all();
    work();
    std::unique_lock<std::mutex> lk(m_);
    done_cv_.wait(lk, [&] { return pending_ == 0; });
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void work() {
    for (;;) {
      int c;
      {
        std::lock_guard<std::mutex> lk(m_);
        if (!job_ || next_ >= chunks_) return;
        c = next_++;
      }
      try {
        (*job_)(c);
      } catch (...) {
        std::lock_guard<std::mutex> lk(m_);
        if (!error_) error_ = std::current_exception();
      }
      std::lock_guard<std::mutex> lk(m_);
      if (--pending_ == 0) done_cv_.notify_all();
    }
  }
  void loop(int) {
    unsigned long seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lk(m_);
        cv_.wait(lk, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      work();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex m_, run_m_;
  std::condition_variable cv_, done_cv_;
  const std::function<void(int)>* job_ = nullptr;
  int chunks_ = 0, next_ = 0, pending_ = 0;
  unsigned long generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

Pool& pool() {
  static Pool p(cpu_threads());
  return p;
}

thread_local bool in_parallel = false;

}  // namespace

void parallel_for(size_t n, const std::function<void(size_t, size_t)>& body, size_t min_chunk) {
  if (n == 0) return;
  const size_t threads = size_t(pool().size());
  size_t chunks = std::min(threads, (n + min_chunk - 1) / std::max<size_t>(1, min_chunk));
  if (chunks <= 1 || in_parallel) {  // nested regions run serially in the calling thread
    body(0, n);
    return;
  }
  const size_t step = (n + chunks - 1) / chunks;
  chunks = (n + step - 1) / step;
  pool().run(int(chunks), [&](int c) {
    in_parallel = true;
    const size_t b = size_t(c) * step, e = std::min(n, b + step);
    try {
      body(b, e);
    } catch (...) {
      in_parallel = false;
      throw;
    }
    in_parallel = false;
  });
}
#endif

}  // namespace stinr
