// The league's log file format (ssl-logtools, ssl-go-tools: ssl-log-player, ssl-log-stats):
//
//   header: "SSL_LOG_FILE" (12 bytes) | int32 version = 1
//   record: int64 receive time, ns | int32 message type | int32 size | size bytes
//
// every integer big-endian. Message types as the league numbers them (MessageType).
// The reader never trusts a size: a record that runs past the end is Truncated, a
// negative or oversize one Corrupt; both end the read, counted, and nothing crashes.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

namespace skuba::ssl_log {

inline constexpr char kHeader[] = "SSL_LOG_FILE"; // 12 characters, no terminator in the file
inline constexpr std::int32_t kVersion = 1;
inline constexpr std::int32_t kMaxRecordBytes = 16 << 20;

enum class MessageType : std::int32_t {
    Blank = 0,
    Unknown = 1,
    Vision2010 = 2,  // legacy SSL_WrapperPacket
    Refbox2013 = 3,  // Referee
    Vision2014 = 4,  // SSL_WrapperPacket
    Tracker2020 = 5, // TrackerWrapperPacket
    Index2021 = 6,
};

std::string encode_header();
std::string encode_record(std::int64_t t_ns, MessageType type, const std::string &payload);

struct Record {
    std::int64_t t_ns = 0;
    std::int32_t type = 0;
    std::string payload;
};

struct FileCloser {
    void operator()(std::FILE *f) const
    {
        if (f)
            std::fclose(f);
    }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

class Writer {
public:
    // Creates (truncates) path and writes the header; ok() false with error() otherwise.
    explicit Writer(const std::string &path);
    bool ok() const { return file_ != nullptr && !failed_; }
    const std::string &error() const { return error_; }
    bool write(std::int64_t t_ns, MessageType type, const std::string &payload);
    std::uint64_t records() const { return records_; }
    void flush();

private:
    File file_;
    std::string error_;
    bool failed_ = false;
    std::uint64_t records_ = 0;
};

class Reader {
public:
    enum class Result { Record, End, Truncated, Corrupt };

    // Opens path and checks the header and version; ok() false with error() otherwise.
    explicit Reader(const std::string &path);
    bool ok() const { return file_ != nullptr && error_.empty(); }
    const std::string &error() const { return error_; }
    Result next(Record &rec);

private:
    File file_;
    std::string error_;
};

} // namespace skuba::ssl_log
