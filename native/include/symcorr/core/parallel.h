#pragma once
/// \file parallel.h
/// \brief Splitting independent work over threads, deterministically.

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace symcorr {

/// \brief Run `work(begin, end)` over [0, n) in `threads` contiguous ranges (0 = the hardware's
/// concurrency), one thread each; ranges depend only on n and the thread count, so work whose
/// items are independent gives the same result however it is split. The first exception thrown
/// by a range is rethrown after all threads have finished.
template <class Work>
void parallel_ranges(long long n, int threads, const Work& work) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<long long>(threads, std::max<long long>(n, 1)));
  if (threads <= 1) {
    work(0LL, n);
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<size_t>(threads));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(threads));
  for (int t = 0; t < threads; ++t) {
    const long long begin = n * t / threads, end = n * (t + 1) / threads;
    pool.emplace_back([&, t, begin, end] {
      try {
        work(begin, end);
      } catch (...) {
        errors[static_cast<size_t>(t)] = std::current_exception();
      }
    });
  }
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace symcorr
