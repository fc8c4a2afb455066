// An LCM event log opened for random access: one pass on open records every event's time
// and file offset, and for every channel (vision: every camera) the list of its events, so
// that the state at any moment (the latest message of every channel at or before it) is a
// binary search per channel and a few reads away, whatever the log's length.
//
// The reader follows the LCM log format (docs/viewer.md): each event is the sync word
// 0xEDA1DA01, event number (int64), timestamp (int64, us), channel length (int32), data
// length (int32), channel, data; big-endian. Bytes that do not form an event are skipped to
// the next sync word and counted (bad_regions()); an event cut short by the end of the file
// is counted too. Nothing in the file can make it crash or allocate without bound.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace skuba::viewer {

struct LogEvent {
    std::int64_t utime = 0;
    std::string channel;
    std::vector<std::uint8_t> data;
};

class LogIndex {
public:
    // Opens and indexes the log; throws std::runtime_error when the file cannot be read.
    explicit LogIndex(const std::string &path);

    struct Entry {
        std::int64_t utime;  // event timestamp, us
        std::int64_t offset; // file offset of the event's sync word
        std::uint32_t key;   // index into keys()
    };

    const std::vector<Entry> &entries() const { return entries_; }
    // Channel keys: the channel name, or "SKUBA_VISION#<camera>" for one camera's frames.
    const std::vector<std::string> &keys() const { return keys_; }
    std::size_t size() const { return entries_.size(); }
    bool empty() const { return entries_.empty(); }
    std::int64_t first_utime() const { return entries_.empty() ? 0 : entries_.front().utime; }
    std::int64_t last_utime() const { return entries_.empty() ? 0 : entries_.back().utime; }

    // Index of the first entry with utime > t (entries().size() if none).
    std::size_t upper_bound(std::int64_t utime) const;
    // For every key, the index of its latest entry with utime <= t (keys without one are left out).
    std::vector<std::size_t> latest_at(std::int64_t utime) const;
    // Index of the first entry after/before t on the channel that defines frames (ground
    // truth if the log has it at half the busiest camera's rate or more, else vision); -1 if none.
    long next_frame(std::int64_t utime) const;
    long previous_frame(std::int64_t utime) const;
    // Whether frames (and so the page's tracks) are the ground truth's samples.
    bool truth_frames() const { return truth_frames_; }

    // Reads entry i; false (and counted in read_failures()) when it no longer reads.
    bool read(std::size_t i, LogEvent &out);

    std::uint64_t bad_regions() const { return bad_regions_; }
    std::uint64_t truncated() const { return truncated_; }
    std::uint64_t out_of_order() const { return out_of_order_; }
    std::uint64_t read_failures() const { return read_failures_; }

private:
    struct FileCloser {
        void operator()(std::FILE *f) const { std::fclose(f); }
    };
    // Reads the event at the current position; false at the end or on a bad header.
    enum class ReadResult { Ok, End, Bad, Truncated };
    ReadResult read_at(std::int64_t offset, LogEvent &out, std::int64_t &next);
    std::uint32_t key_of(const LogEvent &ev);

    std::unique_ptr<std::FILE, FileCloser> file_;
    std::int64_t file_size_ = 0;
    std::vector<Entry> entries_;
    std::vector<std::string> keys_;
    std::unordered_map<std::string, std::uint32_t> key_ids_;
    std::vector<std::vector<std::uint32_t>> per_key_; // entry indices of each key, by time
    std::vector<std::uint32_t> frame_entries_;        // entries of the frame-defining channel
    bool truth_frames_ = false;
    std::uint64_t bad_regions_ = 0;
    std::uint64_t truncated_ = 0;
    std::uint64_t out_of_order_ = 0;
    std::uint64_t read_failures_ = 0;
};

} // namespace skuba::viewer
