// Threads for a loop whose iterations are independent of each other.
//
//   platform::Workers workers;              // as many threads as the machine has cores
//   workers.run(n, 1024, [&](std::size_t begin, std::size_t end) { for (i in [begin, end)) out[i] = f(i); });
//
// run() hands out [0, n) in chunks of min_per_thread / 4 items and returns when every chunk is done. The
// chunks are dealt into one share per taking thread, in order (the caller's own is the first); each thread
// takes the chunks of its own share in turn, then helps with the others'. So a pass over the same items
// as the pass before finds most of its data in its own core's cache, and the faster thread still does
// more, where fixed shares would wait for the slower one. A job that reads shared state and writes only
// its own elements gives the same bits whichever thread runs which chunk, so determinism does not depend
// on the machine.
// Below `min_per_thread` items per thread, fewer threads take part (one: the caller alone, in one call,
// with no hand-off at all), since waking a thread costs microseconds. After a run the helpers watch for
// the next one for 1 ms before they sleep, so a loop run every step finds them awake.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace cw::platform {

class Workers {
 public:
  // `threads` in all, the caller's included; 0: std::thread::hardware_concurrency() (1 if unknown).
  // The helper threads start on the first run() that needs them.
  explicit Workers(unsigned threads = 0);
  ~Workers();
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  unsigned threads() const { return threads_; }
  // How many threads run(n, min_per_thread, …) uses: between 1 and threads().
  unsigned threads_for(std::size_t n, std::size_t min_per_thread) const;
  // The size of the chunks run() hands out.
  static constexpr std::size_t chunk_for(std::size_t min_per_thread) {
    return std::max<std::size_t>(1, min_per_thread / 4);
  }

  // job(begin, end) for each chunk of [0, n). The job must not throw.
  void run(std::size_t n, std::size_t min_per_thread,
           const std::function<void(std::size_t, std::size_t)>& job);

 private:
  void start_helpers();
  void helper_loop(unsigned index);
  void take_chunks(unsigned index);

  unsigned threads_ = 1;
  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  // The current run, written before generation_ moves on and read by the helpers after they see it move.
  const std::function<void(std::size_t, std::size_t)>* job_ = nullptr;
  std::size_t n_ = 0, chunk_ = 1;
  unsigned taking_ = 0;  // threads that take chunks in this run
  // Per share: the next chunk not handed out yet, and the end of the share; a cache line each, as every
  // thread takes from its own.
  struct alignas(64) Share {
    std::atomic<std::size_t> next{0};
    std::size_t end = 0;
  };
  std::unique_ptr<Share[]> shares_;
  std::atomic<unsigned> pending_{0};          // helpers not done with the current run
  std::atomic<std::uint64_t> generation_{0};  // one per run() that hands out work
  std::atomic<bool> stopping_{false};
};

}  // namespace cw::platform
