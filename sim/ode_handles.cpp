#include "sim/ode_handles.hpp"

#include <mutex>

namespace skuba::sim::ode {
namespace {

struct Runtime {
    Runtime()
    {
        dInitODE2(0);
        dAllocateODEDataForThread(dAllocateMaskAll);
    }
    ~Runtime() { dCloseODE(); }
    Runtime(const Runtime &) = delete;
    Runtime &operator=(const Runtime &) = delete;
};

std::mutex g_mutex;
std::weak_ptr<Runtime> g_runtime; // guarded by g_mutex

} // namespace

std::shared_ptr<void> acquire_runtime()
{
    const std::lock_guard<std::mutex> lock(g_mutex);
    std::shared_ptr<Runtime> rt = g_runtime.lock();
    if (!rt) {
        rt = std::make_shared<Runtime>();
        g_runtime = rt;
    }
    return rt;
}

} // namespace skuba::sim::ode
