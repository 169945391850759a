// parallel_for over [0, n): `threads` workers (0: one per hardware thread) take chunks of indices;
// the first exception thrown by a worker stops the others and is rethrown. Used by the CPU distance
// stage (bones in parallel) and the anatomy tools.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace aiw {

template <class F>
void parallel_for(size_t n, int threads, F&& f, size_t chunk = 1) {
  const size_t workers =
      std::min<size_t>(n, threads > 0 ? size_t(threads) : std::max(1u, std::thread::hardware_concurrency()));
  if (workers <= 1) {
    for (size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  std::vector<std::thread> pool;
  for (size_t w = 0; w < workers; ++w)
    pool.emplace_back([&] {
      for (;;) {
        const size_t begin = next.fetch_add(chunk);
        if (begin >= n) return;
        try {
          for (size_t i = begin; i < std::min(n, begin + chunk); ++i) f(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
          next = n;
          return;
        }
      }
    });
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace aiw
