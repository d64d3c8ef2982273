#include "core/json.hpp"

#include <cstdint>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/error.hpp"

namespace stinr {

Json& Json::push(Json v) {
  items_.push_back(std::move(v));
  return *this;
}

Json& Json::set(const std::string& key, Json v) {
  for (auto& f : fields_)
    if (f.first == key) {
      f.second = std::move(v);
      return *this;
    }
  fields_.emplace_back(key, std::move(v));
  return *this;
}

static void write_string(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += char(c);
        }
    }
  }
  out += '"';
}

void Json::write(std::string& out, int indent, int depth) const {
  auto newline = [&](int d) {
    if (indent <= 0) return;
    out += '\n';
    out.append(size_t(d * indent), ' ');
  };
  switch (type_) {
    case Type::Null: out += "null"; break;
    case Type::Bool: out += b_ ? "true" : "false"; break;
    case Type::Number: {
      if (!std::isfinite(d_)) {
        out += "null";
        break;
      }
      char buf[32];
      if (d_ == std::floor(d_) && std::fabs(d_) < 1e15)
        std::snprintf(buf, sizeof buf, "%.0f", d_);
      else
        std::snprintf(buf, sizeof buf, "%.9g", d_);
      out += buf;
      break;
    }
    case Type::String: write_string(out, s_); break;
    case Type::Array:
      out += '[';
      for (size_t i = 0; i < items_.size(); ++i) {
        if (i) out += ',';
        newline(depth + 1);
        items_[i].write(out, indent, depth + 1);
      }
      if (!items_.empty()) newline(depth);
      out += ']';
      break;
    case Type::Object:
      out += '{';
      for (size_t i = 0; i < fields_.size(); ++i) {
        if (i) out += ',';
        newline(depth + 1);
        write_string(out, fields_[i].first);
        out += indent > 0 ? ": " : ":";
        fields_[i].second.write(out, indent, depth + 1);
      }
      if (!fields_.empty()) newline(depth);
      out += '}';
      break;
  }
}

const Json& Json::operator[](const std::string& key) const {
  static const Json null;
  for (const auto& f : fields_)
    if (f.first == key) return f.second;
  return null;
}

bool Json::has(const std::string& key) const {
  for (const auto& f : fields_)
    if (f.first == key) return true;
  return false;
}

namespace {
struct Parser {
  const std::string& t;
  const std::string& what;
  size_t i = 0;
  [[noreturn]] void fail(const std::string& why) const { bad_input(what + ": " + why + " at offset " + std::to_string(i)); }
  void space() {
    while (i < t.size() && (t[i] == ' ' || t[i] == '\n' || t[i] == '\t' || t[i] == '\r')) ++i;
  }
  bool eat(char c) {
    space();
    if (i < t.size() && t[i] == c) return ++i, true;
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail(std::string("expected '") + c + "'");
  }
  std::string string() {
    expect('"');
    std::string s;
    while (true) {
      if (i >= t.size()) fail("unterminated string");
      const char c = t[i++];
      if (c == '"') return s;
      if (uint8_t(c) >= 0x80) {  // raw UTF-8: a whole, shortest sequence, or refused
        utf8(uint8_t(c), s);
        continue;
      }
      if (c != '\\') {
        s += c;
        continue;
      }
      if (i >= t.size()) fail("unterminated escape");
      const char e = t[i++];
      switch (e) {
        case 'n': s += '\n'; break;
        case 't': s += '\t'; break;
        case 'r': s += '\r'; break;
        case 'b': s += '\b'; break;
        case 'f': s += '\f'; break;
        case 'u': {
          if (i + 4 > t.size()) fail("short \\u escape");
          const long v = std::strtol(t.substr(i, 4).c_str(), nullptr, 16);
          i += 4;
          if (v >= 0x80) fail("\\u escape above 0x7f");
          s += char(v);
          break;
        }
        default: s += e;
      }
    }
  }
  // The rest of a UTF-8 sequence whose lead byte `b` was just read (RFC 3629: no overlong forms,
  // no surrogates, nothing above U+10FFFF), appended to s.
  void utf8(uint8_t b, std::string& s) {
    const int n = b >= 0xC2 && b <= 0xDF ? 1 : b >= 0xE0 && b <= 0xEF ? 2 : b >= 0xF0 && b <= 0xF4 ? 3 : -1;
    if (n < 0 || i + size_t(n) > t.size()) fail("invalid UTF-8 in a string");
    const uint8_t b1 = uint8_t(t[i]);
    const uint8_t lo = b == 0xE0 ? 0xA0 : b == 0xF0 ? 0x90 : 0x80, hi = b == 0xED ? 0x9F : b == 0xF4 ? 0x8F : 0xBF;
    if (b1 < lo || b1 > hi) fail("invalid UTF-8 in a string");
    for (int k = 1; k < n; ++k)
      if ((uint8_t(t[i + size_t(k)]) & 0xC0) != 0x80) fail("invalid UTF-8 in a string");
    s += char(b);
    s.append(t, i, size_t(n));
    i += size_t(n);
  }
  Json value(int depth) {
    if (depth > 64) fail("nested too deeply");
    space();
    if (i >= t.size()) fail("unexpected end");
    const char c = t[i];
    if (c == '{') {
      ++i;
      Json o = Json::object();
      if (eat('}')) return o;
      do {
        space();
        const std::string k = string();
        expect(':');
        o.set(k, value(depth + 1));
      } while (eat(','));
      expect('}');
      return o;
    }
    if (c == '[') {
      ++i;
      Json a = Json::array();
      if (eat(']')) return a;
      do a.push(value(depth + 1));
      while (eat(','));
      expect(']');
      return a;
    }
    if (c == '"') return Json(string());
    for (const char* word : {"true", "false", "null"})
      if (t.compare(i, std::char_traits<char>::length(word), word) == 0) {
        i += std::char_traits<char>::length(word);
        return word[0] == 't' ? Json(true) : word[0] == 'f' ? Json(false) : Json();
      }
    const char* start = t.c_str() + i;
    char* end = nullptr;
    const double d = std::strtod(start, &end);
    if (end == start) fail("unexpected character");
    i += size_t(end - start);
    return Json(d);
  }
};
}  // namespace

Json Json::parse(const std::string& text, const std::string& what) {
  Parser p{text, what};
  Json v = p.value(0);
  p.space();
  if (p.i != text.size()) p.fail("trailing characters");
  return v;
}

std::string Json::dump(int indent) const {
  std::string out;
  write(out, indent, 0);
  return out;
}

}  // namespace stinr
