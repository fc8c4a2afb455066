#include "viewer/log_index.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>

#include "common/channels.hpp"
#include "viewer/decode.hpp"

namespace skuba::viewer {
namespace {

constexpr std::uint32_t kSync = 0xEDA1DA01u;
constexpr std::int32_t kMaxChannelLength = 255;           // LCM's own limit is below this
constexpr std::int32_t kMaxDataLength = 64 * 1024 * 1024; // no project message comes near it
constexpr std::size_t kHeaderBytes = 4 + 8 + 8 + 4 + 4;

std::uint64_t be(const std::uint8_t *p, int n)
{
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) {
        v = (v << 8) | p[i];
    }
    return v;
}

bool valid_channel(const std::string &c)
{
    if (c.empty()) {
        return false;
    }
    for (unsigned char ch : c) {
        if (ch < 0x20 || ch >= 0x7f) {
            return false;
        }
    }
    return true;
}

} // namespace

LogIndex::LogIndex(const std::string &path) : file_(std::fopen(path.c_str(), "rb"))
{
    if (!file_) {
        throw std::runtime_error("cannot open the log '" + path + "'");
    }
    if (std::fseek(file_.get(), 0, SEEK_END) != 0) {
        throw std::runtime_error("cannot seek in the log '" + path + "'");
    }
    file_size_ = std::ftell(file_.get());
    if (file_size_ < 0) {
        throw std::runtime_error("cannot tell the size of the log '" + path + "'");
    }
    std::int64_t pos = 0;
    LogEvent ev;
    bool in_bad = false;
    bool sorted = true;
    while (pos < file_size_) {
        std::int64_t next = pos;
        const ReadResult r = read_at(pos, ev, next);
        if (r == ReadResult::End) {
            break;
        }
        if (r == ReadResult::Truncated) {
            ++truncated_;
            break;
        }
        if (r == ReadResult::Bad) {
            if (!in_bad) {
                ++bad_regions_;
                in_bad = true;
            }
            pos = next; // the next candidate sync word
            continue;
        }
        in_bad = false;
        if (!entries_.empty() && ev.utime < entries_.back().utime) {
            sorted = false;
            ++out_of_order_;
        }
        entries_.push_back(Entry{ev.utime, pos, key_of(ev)});
        pos = next;
    }
    if (!sorted) {
        std::stable_sort(entries_.begin(), entries_.end(),
                         [](const Entry &a, const Entry &b) { return a.utime < b.utime; });
    }
    per_key_.assign(keys_.size(), {});
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        per_key_[entries_[i].key].push_back(static_cast<std::uint32_t>(i));
    }
    // Frames: the ground truth's samples, unless the log thins them (a compact match log
    // keeps ground truth at 10 Hz) below half the rate of the busiest camera: then vision's.
    std::size_t truth = 0, camera = 0;
    for (std::size_t k = 0; k < keys_.size(); ++k) {
        if (keys_[k] == channel::kGroundTruth) {
            truth = per_key_[k].size();
        } else if (keys_[k].rfind(std::string(channel::kVision) + "#", 0) == 0) {
            camera = std::max(camera, per_key_[k].size());
        }
    }
    truth_frames_ = truth > 0 && 2 * truth >= camera;
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        const std::string &name = keys_[entries_[i].key];
        if (truth_frames_ ? name == channel::kGroundTruth : name.rfind(channel::kVision, 0) == 0) {
            frame_entries_.push_back(static_cast<std::uint32_t>(i));
        }
    }
}

std::uint32_t LogIndex::key_of(const LogEvent &ev)
{
    const std::string key = state_key(ev.channel, ev.data.data(), ev.data.size());
    auto it = key_ids_.find(key);
    if (it != key_ids_.end()) {
        return it->second;
    }
    const auto id = static_cast<std::uint32_t>(keys_.size());
    keys_.push_back(key);
    key_ids_.emplace(key, id);
    return id;
}

LogIndex::ReadResult LogIndex::read_at(std::int64_t offset, LogEvent &out, std::int64_t &next)
{
    std::FILE *f = file_.get();
    if (offset + static_cast<std::int64_t>(kHeaderBytes) > file_size_) {
        return offset >= file_size_ ? ReadResult::End : ReadResult::Truncated;
    }
    std::array<std::uint8_t, kHeaderBytes> h{};
    if (std::fseek(f, offset, SEEK_SET) != 0 || std::fread(h.data(), 1, h.size(), f) != h.size()) {
        return ReadResult::Truncated;
    }
    auto resync = [&]() {
        // Look for the next sync word after this offset.
        std::int64_t p = offset + 1;
        std::array<std::uint8_t, 4096> buf{};
        std::uint32_t window = 0;
        int have = 0;
        if (std::fseek(f, p, SEEK_SET) != 0) {
            next = file_size_;
            return ReadResult::Bad;
        }
        while (p < file_size_) {
            const std::size_t n = std::fread(buf.data(), 1, buf.size(), f);
            if (n == 0) {
                break;
            }
            for (std::size_t i = 0; i < n; ++i) {
                window = (window << 8) | buf[i];
                ++have;
                if (have >= 4 && window == kSync) {
                    next = p + static_cast<std::int64_t>(i) - 3;
                    return ReadResult::Bad;
                }
            }
            p += static_cast<std::int64_t>(n);
        }
        next = file_size_;
        return ReadResult::Bad;
    };
    if (be(h.data(), 4) != kSync) {
        return resync();
    }
    out.utime = static_cast<std::int64_t>(be(h.data() + 12, 8));
    const auto clen = static_cast<std::int32_t>(be(h.data() + 20, 4));
    const auto dlen = static_cast<std::int32_t>(be(h.data() + 24, 4));
    if (clen <= 0 || clen > kMaxChannelLength || dlen < 0 || dlen > kMaxDataLength) {
        return resync();
    }
    const std::int64_t end = offset + static_cast<std::int64_t>(kHeaderBytes) + clen + dlen;
    if (end > file_size_) {
        return ReadResult::Truncated;
    }
    out.channel.resize(static_cast<std::size_t>(clen));
    out.data.resize(static_cast<std::size_t>(dlen));
    if (std::fread(out.channel.data(), 1, out.channel.size(), f) != out.channel.size() ||
        std::fread(out.data.data(), 1, out.data.size(), f) != out.data.size()) {
        return ReadResult::Truncated;
    }
    if (!valid_channel(out.channel)) {
        return resync();
    }
    next = end;
    return ReadResult::Ok;
}

std::size_t LogIndex::upper_bound(std::int64_t utime) const
{
    auto it = std::upper_bound(entries_.begin(), entries_.end(), utime,
                               [](std::int64_t t, const Entry &e) { return t < e.utime; });
    return static_cast<std::size_t>(it - entries_.begin());
}

std::vector<std::size_t> LogIndex::latest_at(std::int64_t utime) const
{
    std::vector<std::size_t> out;
    for (const auto &list : per_key_) {
        auto it = std::upper_bound(list.begin(), list.end(), utime,
                                   [this](std::int64_t t, std::uint32_t i) { return t < entries_[i].utime; });
        if (it != list.begin()) {
            out.push_back(*(it - 1));
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

long LogIndex::next_frame(std::int64_t utime) const
{
    auto it = std::upper_bound(frame_entries_.begin(), frame_entries_.end(), utime,
                               [this](std::int64_t t, std::uint32_t i) { return t < entries_[i].utime; });
    return it == frame_entries_.end() ? -1 : static_cast<long>(*it);
}

long LogIndex::previous_frame(std::int64_t utime) const
{
    auto it = std::lower_bound(frame_entries_.begin(), frame_entries_.end(), utime,
                               [this](std::uint32_t i, std::int64_t t) { return entries_[i].utime < t; });
    return it == frame_entries_.begin() ? -1 : static_cast<long>(*(it - 1));
}

bool LogIndex::read(std::size_t i, LogEvent &out)
{
    if (i >= entries_.size()) {
        return false;
    }
    std::int64_t next = 0;
    if (read_at(entries_[i].offset, out, next) != ReadResult::Ok) {
        ++read_failures_;
        return false;
    }
    return true;
}

} // namespace skuba::viewer
