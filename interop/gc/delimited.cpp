#include "interop/gc/delimited.hpp"

namespace skuba::gc {

void append_varint(std::string &out, std::uint64_t value)
{
    while (value >= 0x80) {
        out.push_back(static_cast<char>((value & 0x7F) | 0x80));
        value >>= 7;
    }
    out.push_back(static_cast<char>(value));
}

std::optional<std::uint64_t> parse_varint(const std::uint8_t *data, std::size_t len, std::size_t &used,
                                          bool &need_more)
{
    std::uint64_t value = 0;
    need_more = false;
    for (std::size_t i = 0; i < 10; ++i) {
        if (i >= len) {
            need_more = true;
            return std::nullopt;
        }
        const std::uint8_t b = data[i];
        if (i == 9 && b > 1) {
            return std::nullopt; // more than 64 bits
        }
        value |= static_cast<std::uint64_t>(b & 0x7F) << (7 * i);
        if ((b & 0x80) == 0) {
            used = i + 1;
            return value;
        }
    }
    return std::nullopt;
}

std::string delimit_bytes(const std::string &payload)
{
    std::string out;
    out.reserve(payload.size() + 5);
    append_varint(out, payload.size());
    out += payload;
    return out;
}

std::string delimit(const google::protobuf::MessageLite &msg)
{
    return delimit_bytes(msg.SerializeAsString());
}

void DelimitedReader::feed(const void *data, std::size_t len)
{
    if (failed_ || len == 0) {
        return;
    }
    if (pos_ > 0 && pos_ == buf_.size()) {
        buf_.clear();
        pos_ = 0;
    } else if (pos_ > 65536) {
        buf_.erase(0, pos_);
        pos_ = 0;
    }
    buf_.append(static_cast<const char *>(data), len);
}

DelimitedReader::Result DelimitedReader::next(std::string &payload)
{
    if (failed_) {
        return Result::Error;
    }
    const auto *p = reinterpret_cast<const std::uint8_t *>(buf_.data()) + pos_;
    const std::size_t avail = buf_.size() - pos_;
    std::size_t used = 0;
    bool need_more = false;
    const auto size = parse_varint(p, avail, used, need_more);
    if (!size) {
        if (need_more) {
            return Result::NeedMore;
        }
        ++bad_prefix_;
        failed_ = true;
        return Result::Error;
    }
    if (*size > max_) {
        ++oversize_;
        failed_ = true;
        return Result::Error;
    }
    if (avail - used < *size) {
        return Result::NeedMore;
    }
    payload.assign(reinterpret_cast<const char *>(p + used), static_cast<std::size_t>(*size));
    pos_ += used + static_cast<std::size_t>(*size);
    ++frames_;
    return Result::Frame;
}

void DelimitedReader::reset()
{
    buf_.clear();
    pos_ = 0;
    failed_ = false;
}

} // namespace skuba::gc
