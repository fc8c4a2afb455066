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

constexpr std::uint64_t make_ticket(std::uint32_t generation, std::size_t n, std::size_t next)
{
    return (static_cast<std::uint64_t>(generation) << 32) | (static_cast<std::uint64_t>(n) << 16) |
           static_cast<std::uint64_t>(next);
}

} // namespace

ThreadPool::ThreadPool(int threads) : threads_(threads < 1 ? 1 : threads)
{
    for (int rank = 1; rank < threads_; ++rank) {
        workers_.emplace_back([this] { worker(); });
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

void ThreadPool::take_indices(std::uint32_t generation) noexcept
{
    std::uint64_t t = ticket_.load();
    for (;;) {
        if (static_cast<std::uint32_t>(t >> 32) != generation) {
            return;
        }
        const std::size_t n = static_cast<std::size_t>((t >> 16) & 0xFFFFu);
        const std::size_t first = static_cast<std::size_t>(t & 0xFFFFu);
        if (first >= n) {
            return;
        }
        // Guided: a share of what is left, so the last claims are single indices and the
        // threads finish together (the regions are few and long: one per physics step).
        const std::size_t count = std::max<std::size_t>(1, (n - first) / chunk_);
        if (!ticket_.compare_exchange_weak(t, t + count)) {
            continue; // t now holds the current ticket
        }
        // Indices [first, first + count) of this region are ours: the caller waits for
        // them, so job_ stays valid.
        for (std::size_t i = first; i < first + count; ++i) {
            try {
                (*job_)(i);
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex_);
                if (!error_ || i < error_index_) {
                    error_ = std::current_exception();
                    error_index_ = i;
                }
            }
        }
        done_.fetch_add(count);
        t = ticket_.load();
    }
}

void ThreadPool::worker()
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
        take_indices(g);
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
    // A few claims per thread: fewer atomic operations on the shared ticket than one per
    // index, and still a share left for the caller if a worker is descheduled.
    chunk_ = 2 * static_cast<std::size_t>(threads_);
    done_.store(0);
    const std::uint32_t g = generation_.load() + 1;
    ticket_.store(make_ticket(g, n, 0));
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
    take_indices(g);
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
