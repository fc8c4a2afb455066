#include "referee/referee_node.hpp"

#include "common/channels.hpp"
#include "skuba/ground_truth_t.hpp"

namespace skuba::referee {

RefereeNode::RefereeNode(const RefereeConfig &config, Bus &bus) : bus_(bus), referee_(config)
{
    bus_.subscribe<ground_truth_t>(channel::kGroundTruth, [this](const ground_truth_t &m) {
        ++counters_.ground_truth;
        if (auto w = source_.convert(m)) {
            on_world(*w);
        }
    });
}

void RefereeNode::on_world(const WorldSnapshot &world)
{
    RefereeOutput out = referee_.step(world);
    for (const auto &e : out.events) {
        bus_.publish(channel::kGameEvents, e);
        ++counters_.events_published;
    }
    if (out.place_ball) {
        bus_.publish(channel::kSimControl, *out.place_ball);
        ++counters_.ball_placements_published;
    }
    if (out.publish) {
        bus_.publish(channel::kReferee, out.message);
        ++counters_.referee_published;
    }
    last_message_ = out.message;
}

std::string RefereeNode::summary_json(const std::vector<std::pair<std::string, std::string>> &extra)
{
    MatchStatistics stats = referee_.statistics();
    stats.input = source_.counters();
    return skuba::referee::summary_json(stats, extra);
}

} // namespace skuba::referee
