#include "sim/fil/scheduler.hpp"

#include <stdexcept>
#include <utility>

namespace skuba::sim {

size_t Scheduler::add(std::string name, int64_t period_clocks, int64_t phase_clocks, Task task)
{
    if (period_clocks <= 0 || phase_clocks < 0 || !task) {
        throw std::invalid_argument("Scheduler::add(" + name + "): period must be > 0, phase >= 0, task set");
    }
    tasks_.push_back(Entry{std::move(name), period_clocks, now_ + phase_clocks, 0, std::move(task)});
    return tasks_.size() - 1;
}

void Scheduler::set_period(size_t id, int64_t period_clocks)
{
    if (period_clocks <= 0) {
        throw std::invalid_argument("Scheduler::set_period: period must be > 0");
    }
    tasks_.at(id).period = period_clocks;
}

void Scheduler::run_until(int64_t until_clocks)
{
    for (;;) {
        // The earliest due task; ties go to the one added first (a fixed order).
        Entry *due = nullptr;
        for (Entry &e : tasks_) {
            if (e.next <= until_clocks && (due == nullptr || e.next < due->next)) {
                due = &e;
            }
        }
        if (due == nullptr) {
            break;
        }
        now_ = due->next;
        due->next += due->period;
        ++due->runs;
        due->task(now_);
        if (stop_) {
            stop_ = false;
            return;
        }
    }
    now_ = until_clocks;
}

} // namespace skuba::sim
