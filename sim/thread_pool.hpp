// A small persistent pool for the simulator's per-robot parallel regions (one per physics
// step, several hundred per simulated second): threads - 1 workers that spin briefly on a generation
// counter between regions, then yield, then sleep, so an idle simulator does not burn
// its cores.
//
// Determinism: parallel_for(n, fn) runs every index exactly once and returns only when
// all have run; which thread runs an index is not fixed (threads claim the next indices
// from a shared ticket, 1 / (2 threads) of those left at a time, so a worker the OS has
// descheduled delays at most its claim: the caller takes the rest). A region whose
// indices touch disjoint state therefore computes exactly what the serial loop computes,
// for any number of threads.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace skuba::sim {

class ThreadPool {
public:
    // threads <= 1: no workers, parallel_for runs the loop on the caller.
    explicit ThreadPool(int threads);
    ~ThreadPool();
    ThreadPool(const ThreadPool &) = delete;
    ThreadPool &operator=(const ThreadPool &) = delete;

    int threads() const { return threads_; }
    // parallel_for calls with n > 0 so far (on one thread too): each is one synchronisation
    // of the pool's threads when there are workers.
    std::uint64_t regions() const { return regions_; }

    // fn(i) for every i in [0, n), n < 65536; the caller takes part. An exception thrown
    // by fn is rethrown here (that of the lowest index) after every index has finished.
    void parallel_for(std::size_t n, const std::function<void(std::size_t)> &fn);

private:
    void worker();
    // Takes indices of region `generation` from the ticket until none is left.
    void take_indices(std::uint32_t generation) noexcept;

    int threads_;
    std::uint64_t regions_ = 0;
    std::vector<std::thread> workers_;
    const std::function<void(std::size_t)> *job_ = nullptr;
    std::size_t chunk_ = 2; // a claim takes what is left / chunk_ (at least 1) indices
    // (generation << 32) | (n << 16) | next index: a thread takes an index only from the
    // region it woke for (compare-and-swap on the whole word).
    std::atomic<std::uint64_t> ticket_{0};
    std::atomic<std::uint32_t> generation_{0};
    std::atomic<std::size_t> done_{0};
    std::atomic<bool> stop_{false};
    std::mutex error_mutex_;
    std::exception_ptr error_;
    std::size_t error_index_ = 0;
    std::mutex sleep_mutex_;
    std::condition_variable wake_;
    std::atomic<int> sleepers_{0};
};

} // namespace skuba::sim
