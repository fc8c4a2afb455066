#include "sim/thread_pool.hpp"

#include <algorithm>
#include <stdexcept>

namespace skuba::sim {
namespace {

// Spin this many polls before yielding, and yield this many times before sleeping: a
// region follows the previous one within microseconds while the simulation runs.
constexpr int kSpinPolls = 4000;
constexpr int kYieldPolls = 20000;

inline void cpu_relax()
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

constexpr std::uint64_t make_claim(std::uint32_t generation, std::size_t end, std::size_t next)
{
    return (static_cast<std::uint64_t>(generation) << 32) | (static_cast<std::uint64_t>(end) << 16) |
           static_cast<std::uint64_t>(next);
}

} // namespace

ThreadPool::ThreadPool(int threads)
    : threads_(threads < 1 ? 1 : threads), blocks_(static_cast<std::size_t>(threads_))
{
    for (int rank = 1; rank < threads_; ++rank) {
        workers_.emplace_back([this, rank] { worker(rank); });
    }
}

ThreadPool::~ThreadPool()
{
    {
        std::lock_guard<std::mutex> lock(sleep_mutex_);
        stop_.store(true);
        generation_.fetch_add(1);
    }
    wake_.notify_all();
    for (std::thread &t : workers_) {
        t.join();
    }
}

void ThreadPool::take_indices(std::uint32_t generation, int rank) noexcept
{
    bool late = false;
    std::size_t ran = 0; // counted once at the end: done_ is shared by every thread
    for (int k = 0; k < threads_ && !late; ++k) {
        std::atomic<std::uint64_t> &word = blocks_[static_cast<std::size_t>((rank + k) % threads_)].word;
        std::uint64_t t = word.load();
        for (;;) {
            if (static_cast<std::uint32_t>(t >> 32) != generation) {
                late = true; // the region is over (this thread woke late for it)
                break;
            }
            const std::size_t end = static_cast<std::size_t>((t >> 16) & 0xFFFFu);
            const std::size_t i = static_cast<std::size_t>(t & 0xFFFFu);
            if (i >= end) {
                break; // this block is taken: the next one
            }
            if (!word.compare_exchange_weak(t, t + 1)) {
                continue; // t now holds the current word
            }
            // Index i of this region is ours: the caller waits for it, so job_ stays valid.
            try {
                (*job_)(i);
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex_);
                if (!error_ || i < error_index_) {
                    error_ = std::current_exception();
                    error_index_ = i;
                }
            }
            ++ran;
            t = word.load();
        }
    }
    if (ran > 0) {
        done_.fetch_add(ran);
    }
}

void ThreadPool::worker(int rank)
{
    std::uint32_t seen = 0;
    for (;;) {
        int polls = 0;
        std::uint32_t g = generation_.load();
        while (g == seen) {
            if (polls < kSpinPolls) {
                cpu_relax();
            } else if (polls < kSpinPolls + kYieldPolls) {
                std::this_thread::yield();
            } else {
                std::unique_lock<std::mutex> lock(sleep_mutex_);
                sleepers_.fetch_add(1);
                wake_.wait(lock, [&] { return generation_.load() != seen; });
                sleepers_.fetch_sub(1);
            }
            ++polls;
            g = generation_.load();
        }
        seen = g;
        if (stop_.load()) {
            return;
        }
        take_indices(g, rank);
    }
}

void ThreadPool::parallel_for(std::size_t n, const std::function<void(std::size_t)> &fn)
{
    if (n > 0) {
        ++regions_;
    }
    if (threads_ == 1 || n <= 1) {
        for (std::size_t i = 0; i < n; ++i) {
            fn(i);
        }
        return;
    }
    if (n > 0xFFFFu) {
        throw std::invalid_argument("ThreadPool::parallel_for: more than 65535 indices");
    }
    job_ = &fn;
    done_.store(0);
    const std::uint32_t g = generation_.load() + 1;
    const std::size_t threads = static_cast<std::size_t>(threads_);
    for (std::size_t r = 0; r < threads; ++r) {
        blocks_[r].word.store(make_claim(g, n * (r + 1) / threads, n * r / threads));
    }
    if (sleepers_.load() > 0) {
        {
            std::lock_guard<std::mutex> lock(sleep_mutex_);
            generation_.store(g);
        }
        wake_.notify_all();
    } else {
        generation_.store(g);
        // A worker that was about to sleep sees the new generation in its wait predicate
        // (sequentially consistent with the load above); wake one that already waits.
        if (sleepers_.load() > 0) {
            std::lock_guard<std::mutex> lock(sleep_mutex_);
            wake_.notify_all();
        }
    }
    take_indices(g, 0);
    int polls = 0;
    while (done_.load() != n) {
        if (++polls < kSpinPolls) {
            cpu_relax();
        } else {
            std::this_thread::yield();
        }
    }
    job_ = nullptr;
    if (error_) {
        std::exception_ptr e = error_;
        error_ = nullptr;
        std::rethrow_exception(e);
    }
}

} // namespace skuba::sim
