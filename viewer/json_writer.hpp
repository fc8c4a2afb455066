// A small JSON writer: objects, arrays, numbers (non-finite ones become null) and strings
// (control and non-ASCII bytes escaped, so the output is always valid UTF-8 whatever bytes a
// message carried).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace skuba::viewer {

class JsonWriter {
public:
    JsonWriter &begin_object()
    {
        separate();
        out_ += '{';
        first_ = true;
        return *this;
    }
    JsonWriter &end_object()
    {
        out_ += '}';
        first_ = false;
        return *this;
    }
    JsonWriter &begin_array()
    {
        separate();
        out_ += '[';
        first_ = true;
        return *this;
    }
    JsonWriter &end_array()
    {
        out_ += ']';
        first_ = false;
        return *this;
    }
    // Writes "name": ; the value follows.
    JsonWriter &key(std::string_view name)
    {
        separate();
        quoted(name);
        out_ += ':';
        first_ = true; // the value needs no comma
        return *this;
    }
    JsonWriter &value(double v)
    {
        separate();
        if (!std::isfinite(v)) {
            out_ += "null";
        } else {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.9g", v);
            out_ += buf;
        }
        return *this;
    }
    JsonWriter &value(std::int64_t v)
    {
        separate();
        out_ += std::to_string(v);
        return *this;
    }
    JsonWriter &value(int v) { return value(static_cast<std::int64_t>(v)); }
    JsonWriter &value(bool v)
    {
        separate();
        out_ += v ? "true" : "false";
        return *this;
    }
    JsonWriter &value(std::string_view s)
    {
        separate();
        quoted(s);
        return *this;
    }
    JsonWriter &value(const char *s) { return value(std::string_view(s)); }
    JsonWriter &null()
    {
        separate();
        out_ += "null";
        return *this;
    }
    // A value that is already JSON.
    JsonWriter &raw(std::string_view json)
    {
        separate();
        out_ += json;
        return *this;
    }
    template <class T> JsonWriter &field(std::string_view name, const T &v)
    {
        key(name);
        return value(v);
    }

    const std::string &str() const { return out_; }
    std::string take() { return std::move(out_); }

private:
    void separate()
    {
        if (!first_) {
            out_ += ',';
        }
        first_ = false;
    }
    void quoted(std::string_view s)
    {
        out_ += '"';
        for (unsigned char c : s) {
            if (c == '"' || c == '\\') {
                out_ += '\\';
                out_ += static_cast<char>(c);
            } else if (c < 0x20 || c >= 0x7f) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out_ += buf;
            } else {
                out_ += static_cast<char>(c);
            }
        }
        out_ += '"';
    }

    std::string out_;
    bool first_ = true;
};

} // namespace skuba::viewer
