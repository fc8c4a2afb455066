#include "interop/ssl_log/log_format.hpp"

#include <cerrno>
#include <cstring>

namespace skuba::ssl_log {

namespace {

void put_be(std::string &out, std::uint64_t v, int bytes)
{
    for (int i = bytes - 1; i >= 0; --i) {
        out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
    }
}

std::uint64_t get_be(const unsigned char *p, int bytes)
{
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) {
        v = (v << 8) | p[i];
    }
    return v;
}

} // namespace

std::string encode_header()
{
    std::string out(kHeader, 12);
    put_be(out, static_cast<std::uint32_t>(kVersion), 4);
    return out;
}

std::string encode_record(std::int64_t t_ns, MessageType type, const std::string &payload)
{
    std::string out;
    out.reserve(16 + payload.size());
    put_be(out, static_cast<std::uint64_t>(t_ns), 8);
    put_be(out, static_cast<std::uint32_t>(type), 4);
    put_be(out, static_cast<std::uint32_t>(payload.size()), 4);
    out += payload;
    return out;
}

Writer::Writer(const std::string &path) : file_(std::fopen(path.c_str(), "wb"))
{
    if (!file_) {
        error_ = "cannot create " + path + ": " + std::strerror(errno);
        return;
    }
    const std::string h = encode_header();
    if (std::fwrite(h.data(), 1, h.size(), file_.get()) != h.size()) {
        failed_ = true;
        error_ = "cannot write " + path;
    }
}

bool Writer::write(std::int64_t t_ns, MessageType type, const std::string &payload)
{
    if (!ok() || payload.size() > static_cast<std::size_t>(kMaxRecordBytes)) {
        return false;
    }
    const std::string rec = encode_record(t_ns, type, payload);
    if (std::fwrite(rec.data(), 1, rec.size(), file_.get()) != rec.size()) {
        failed_ = true;
        error_ = "write failed";
        return false;
    }
    ++records_;
    return true;
}

void Writer::flush()
{
    if (file_) {
        std::fflush(file_.get());
    }
}

Reader::Reader(const std::string &path) : file_(std::fopen(path.c_str(), "rb"))
{
    if (!file_) {
        error_ = "cannot open " + path + ": " + std::strerror(errno);
        return;
    }
    unsigned char h[16];
    if (std::fread(h, 1, sizeof h, file_.get()) != sizeof h || std::memcmp(h, kHeader, 12) != 0) {
        error_ = path + " is not an SSL log file (no SSL_LOG_FILE header)";
        return;
    }
    const auto version = static_cast<std::int32_t>(get_be(h + 12, 4));
    if (version != kVersion) {
        error_ = path + ": log format version " + std::to_string(version) + " (only 1 is known)";
    }
}

Reader::Result Reader::next(Record &rec)
{
    if (!ok()) {
        return Result::Corrupt;
    }
    unsigned char h[16];
    const std::size_t n = std::fread(h, 1, sizeof h, file_.get());
    if (n == 0) {
        return Result::End;
    }
    if (n < sizeof h) {
        return Result::Truncated;
    }
    rec.t_ns = static_cast<std::int64_t>(get_be(h, 8));
    rec.type = static_cast<std::int32_t>(get_be(h + 8, 4));
    const auto size = static_cast<std::int32_t>(get_be(h + 12, 4));
    if (size < 0 || size > kMaxRecordBytes) {
        return Result::Corrupt;
    }
    rec.payload.resize(static_cast<std::size_t>(size));
    if (size > 0 &&
        std::fread(rec.payload.data(), 1, rec.payload.size(), file_.get()) != rec.payload.size()) {
        return Result::Truncated;
    }
    return Result::Record;
}

} // namespace skuba::ssl_log
