#pragma once
// Runs f(0..n-1) on `jobs` threads and returns the results in index order.
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace gk::app {

/// f(i) for every i in [0, n), on up to `jobs` threads; results in index order whatever
/// the threads' timing. f(0) runs alone first (Box2D 2.4 fills a global table lazily on
/// the first contact). The first exception any call throws is rethrown here.
template <class F>
auto parallelMap(int n, int jobs, F&& f) -> std::vector<decltype(f(0))> {
  using R = decltype(f(0));
  std::vector<R> out(static_cast<std::size_t>(std::max(0, n)));
  if (n <= 0) return out;
  out[0] = f(0);
  std::atomic<int> next{1};
  std::exception_ptr failure;
  std::mutex mutex;
  std::vector<std::thread> workers;
  for (int w = 0; w < std::clamp(jobs, 1, n); ++w) {
    workers.emplace_back([&] {
      for (int i = next++; i < n; i = next++) {
        try {
          out[static_cast<std::size_t>(i)] = f(i);
        } catch (...) {
          std::lock_guard lock(mutex);
          if (!failure) failure = std::current_exception();
          next = n;
        }
      }
    });
  }
  for (std::thread& t : workers) t.join();
  if (failure) std::rethrow_exception(failure);
  return out;
}

} // namespace gk::app
