// A small persistent pool for the simulator's per-robot parallel regions (one per physics
// step, several hundred per simulated second): threads - 1 workers that spin briefly on a generation
// counter between regions, then yield, then sleep, so an idle simulator does not burn
// its cores.
//
// Determinism: parallel_for(n, fn) runs every index exactly once and returns only when
// all have run; which thread runs an index is not fixed. Each thread owns a contiguous
// block of the indices (thread r of T: [n r / T, n (r + 1) / T)), so a robot's state
// stays in the caches of the core that ran it last region; a thread that has finished
// its block takes indices from the others' (a worker the OS has descheduled delays the
// region by at most the index it is running). A region whose indices touch disjoint
// state therefore computes exactly what the serial loop computes, for any number of
// threads.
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
    void worker(int rank);
    // Runs indices of region `generation`: this thread's block first, then what is left
    // of the others'.
    void take_indices(std::uint32_t generation, int rank) noexcept;

    int threads_;
    std::uint64_t regions_ = 0;
    std::vector<std::thread> workers_;
    const std::function<void(std::size_t)> *job_ = nullptr;
    // One claim word per thread's block, each on its own cache line:
    // (generation << 32) | (end << 16) | next index. A thread takes an index only from the
    // region it woke for (compare-and-swap on the whole word).
    struct alignas(64) Block {
        std::atomic<std::uint64_t> word{0};
    };
    std::vector<Block> blocks_;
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
