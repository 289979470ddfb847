#include "clearway/platform/workers.hpp"

#include <algorithm>
#include <chrono>

namespace cw::platform {

namespace {

// A thread woken from sleep starts 30-60 µs later on a virtual machine, a tenth of a pass over 10,000
// cars' poses. So a thread that has finished its range, or waits for the others, first watches for the
// next event this long (µs) before it sleeps. OpenMP runtimes do the same (their "block time").
constexpr auto kSpin = std::chrono::microseconds(1000);

void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

template <class Ready>
bool spin_until(Ready ready) {
  const auto deadline = std::chrono::steady_clock::now() + kSpin;
  for (int i = 0;; ++i) {
    if (ready()) return true;
    relax();
    if ((i & 63) == 63) {
      if (std::chrono::steady_clock::now() > deadline) return ready();
      std::this_thread::yield();  // a thread with work on this core goes first
    }
  }
}

}  // namespace

Workers::Workers(unsigned threads) {
  if (threads == 0) threads = std::thread::hardware_concurrency();
  threads_ = std::max(1u, threads);
  shares_ = std::make_unique<Share[]>(threads_);
}

Workers::~Workers() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_.store(true, std::memory_order_release);
  }
  wake_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

unsigned Workers::threads_for(std::size_t n, std::size_t min_per_thread) const {
  const std::size_t by_size = n / std::max<std::size_t>(min_per_thread, 1);
  return static_cast<unsigned>(std::clamp<std::size_t>(by_size, 1, threads_));
}

void Workers::start_helpers() {
  helpers_.reserve(threads_ - 1);
  for (unsigned i = 1; i < threads_; ++i) helpers_.emplace_back([this, i] { helper_loop(i); });
}

void Workers::take_chunks(unsigned index) {
  for (unsigned k = 0; k < taking_; ++k) {
    Share& share = shares_[(index + k) % taking_];
    for (;;) {
      const std::size_t c = share.next.fetch_add(1, std::memory_order_relaxed);
      if (c >= share.end) break;
      (*job_)(c * chunk_, std::min((c + 1) * chunk_, n_));
    }
  }
}

void Workers::run(std::size_t n, std::size_t min_per_thread,
                  const std::function<void(std::size_t, std::size_t)>& job) {
  const unsigned taking = threads_for(n, min_per_thread);
  if (taking <= 1) {
    if (n > 0) job(0, n);
    return;
  }
  if (helpers_.empty()) start_helpers();
  // Every helper takes part in every run, those left out only to say so, so that none can still be
  // reading this run's fields when the next run writes them.
  job_ = &job;
  n_ = n;
  chunk_ = chunk_for(min_per_thread);
  taking_ = taking;
  const std::size_t chunks = (n + chunk_ - 1) / chunk_;
  for (unsigned i = 0; i < taking; ++i) {
    shares_[i].next.store(chunks * i / taking, std::memory_order_relaxed);
    shares_[i].end = chunks * (i + 1) / taking;
  }
  pending_.store(threads_ - 1, std::memory_order_relaxed);
  {
    const std::lock_guard<std::mutex> lock(mutex_);  // a helper going to sleep sees it or is woken
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  take_chunks(0);
  if (!spin_until([this] { return pending_.load(std::memory_order_acquire) == 0; })) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_.load(std::memory_order_acquire) == 0; });
  }
  job_ = nullptr;
}

void Workers::helper_loop(unsigned index) {
  std::uint64_t seen = 0;
  for (;;) {
    auto next = [&] {
      return stopping_.load(std::memory_order_acquire) || generation_.load(std::memory_order_acquire) != seen;
    };
    if (!spin_until(next)) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, next);
    }
    if (stopping_.load(std::memory_order_acquire)) return;
    seen = generation_.load(std::memory_order_acquire);
    if (index < taking_) take_chunks(index);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      const std::lock_guard<std::mutex> lock(mutex_);
      done_.notify_one();
    }
  }
}

}  // namespace cw::platform
