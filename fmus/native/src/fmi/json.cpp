#include "ismpc/fmi/json.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>

#include "ismpc/common/plan.hpp"

namespace ismpc::json {

const char* kind_name(Value::Kind kind) {
  switch (kind) {
    case Value::Kind::null: return "null";
    case Value::Kind::boolean: return "a boolean";
    case Value::Kind::number: return "a number";
    case Value::Kind::string: return "a string";
    case Value::Kind::array: return "a list";
    case Value::Kind::object: return "a mapping";
  }
  return "?";
}

namespace {

[[noreturn]] void wrong(const std::string& where, const char* wanted, Value::Kind got) {
  throw ConfigError(where + ": expected " + wanted + ", got " + kind_name(got));
}

}  // namespace

double Value::number(const std::string& where) const {
  if (kind_ != Kind::number) wrong(where, "a number", kind_);
  return number_;
}
bool Value::boolean(const std::string& where) const {
  if (kind_ != Kind::boolean) wrong(where, "a boolean", kind_);
  return boolean_;
}
const std::string& Value::string(const std::string& where) const {
  if (kind_ != Kind::string) wrong(where, "a string", kind_);
  return string_;
}
const std::vector<Value>& Value::array(const std::string& where) const {
  if (kind_ != Kind::array) wrong(where, "a list", kind_);
  return array_;
}
const std::map<std::string, Value>& Value::object(const std::string& where) const {
  if (kind_ != Kind::object) wrong(where, "a mapping", kind_);
  return object_;
}
const Value* Value::find(const std::string& key) const {
  if (kind_ != Kind::object) return nullptr;
  auto it = object_.find(key);
  return it == object_.end() ? nullptr : &it->second;
}

class Parser {
 public:
  explicit Parser(const std::string& text) : s_(text) {}

  Value document() {
    Value v = value(0);
    space();
    if (i_ != s_.size()) fail("unexpected text after the value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError("not valid JSON at character " + std::to_string(i_) + ": " + what);
  }
  void space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  bool literal(const char* word) {
    std::size_t n = 0;
    while (word[n] != '\0') ++n;
    if (s_.compare(i_, n, word) != 0) return false;
    i_ += n;
    return true;
  }
  Value value(int depth) {
    if (depth > 64) fail("nested too deeply");
    space();
    if (i_ >= s_.size()) fail("a value is missing");
    Value v;
    const char c = s_[i_];
    if (c == '{') {
      v.kind_ = Value::Kind::object;
      ++i_;
      space();
      if (i_ < s_.size() && s_[i_] == '}') { ++i_; return v; }
      for (;;) {
        space();
        if (i_ >= s_.size() || s_[i_] != '"') fail("a key (a string in double quotes) is expected");
        std::string key = string();
        space();
        if (i_ >= s_.size() || s_[i_] != ':') fail("':' is expected after a key");
        ++i_;
        v.object_[key] = value(depth + 1);
        space();
        if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
        if (i_ < s_.size() && s_[i_] == '}') { ++i_; return v; }
        fail("',' or '}' is expected");
      }
    }
    if (c == '[') {
      v.kind_ = Value::Kind::array;
      ++i_;
      space();
      if (i_ < s_.size() && s_[i_] == ']') { ++i_; return v; }
      for (;;) {
        v.array_.push_back(value(depth + 1));
        space();
        if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
        if (i_ < s_.size() && s_[i_] == ']') { ++i_; return v; }
        fail("',' or ']' is expected");
      }
    }
    if (c == '"') {
      v.kind_ = Value::Kind::string;
      v.string_ = string();
      return v;
    }
    if (literal("true")) { v.kind_ = Value::Kind::boolean; v.boolean_ = true; return v; }
    if (literal("false")) { v.kind_ = Value::Kind::boolean; return v; }
    if (literal("null")) return v;
    v.kind_ = Value::Kind::number;
    if (literal("NaN")) { v.number_ = std::numeric_limits<double>::quiet_NaN(); return v; }
    if (literal("Infinity")) { v.number_ = std::numeric_limits<double>::infinity(); return v; }
    if (literal("-Infinity")) { v.number_ = -std::numeric_limits<double>::infinity(); return v; }
    const std::size_t start = i_;
    if (i_ < s_.size() && s_[i_] == '-') ++i_;
    while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.' ||
                              s_[i_] == 'e' || s_[i_] == 'E' || s_[i_] == '+' || s_[i_] == '-'))
      ++i_;
    const std::string token = s_.substr(start, i_ - start);
    char* end = nullptr;
    v.number_ = std::strtod(token.c_str(), &end);
    if (token.empty() || end != token.c_str() + token.size()) {
      i_ = start;
      fail("a value (number, string, list, mapping, true, false or null) is expected");
    }
    return v;
  }
  std::string string() {
    ++i_;  // the opening quote
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c != '\\') { out += c; continue; }
      if (i_ >= s_.size()) break;
      const char e = s_[i_++];
      switch (e) {
        case 'n': out += '\n'; break;
        case 't': out += '\t'; break;
        case 'r': out += '\r'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'u': {
          if (i_ + 4 > s_.size()) fail("a \\u escape needs 4 hex digits");
          const unsigned code = static_cast<unsigned>(std::strtoul(s_.substr(i_, 4).c_str(), nullptr, 16));
          i_ += 4;
          if (code < 0x80) out += static_cast<char>(code);
          else if (code < 0x800) { out += static_cast<char>(0xC0 | (code >> 6)); out += static_cast<char>(0x80 | (code & 0x3F)); }
          else { out += static_cast<char>(0xE0 | (code >> 12)); out += static_cast<char>(0x80 | ((code >> 6) & 0x3F)); out += static_cast<char>(0x80 | (code & 0x3F)); }
          break;
        }
        default: out += e;  // \" \\ \/
      }
    }
    if (i_ >= s_.size()) fail("a string is not closed");
    ++i_;
    return out;
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

Value Value::parse(const std::string& text) { return Parser(text).document(); }

}  // namespace ismpc::json
