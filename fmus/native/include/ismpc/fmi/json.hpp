// A small JSON reader for the FMUs' String parameters (terrain, footstep lists) and resource
// files. Numbers are doubles; Python's Infinity, -Infinity and NaN literals are accepted (its
// json module writes them). ConfigError gives the offset of a syntax error.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ismpc::json {

class Value {
 public:
  enum class Kind { null, boolean, number, string, array, object };

  Value() = default;  // null
  // A number: how the FMUs hand a numeric FMI parameter to the code that reads JSON values.
  explicit Value(double number) : kind_(Kind::number), number_(number) {}

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::null; }
  bool is_number() const { return kind_ == Kind::number; }
  bool is_string() const { return kind_ == Kind::string; }
  bool is_array() const { return kind_ == Kind::array; }
  bool is_object() const { return kind_ == Kind::object; }

  // ConfigError naming `where` when the value is of another kind.
  double number(const std::string& where) const;
  bool boolean(const std::string& where) const;
  const std::string& string(const std::string& where) const;
  const std::vector<Value>& array(const std::string& where) const;
  const std::map<std::string, Value>& object(const std::string& where) const;

  // The member `key` of an object; nullptr when absent.
  const Value* find(const std::string& key) const;

  static Value parse(const std::string& text);  // ConfigError on a syntax error

 private:
  friend class Parser;
  Kind kind_ = Kind::null;
  bool boolean_ = false;
  double number_ = 0;
  std::string string_;
  std::vector<Value> array_;
  std::map<std::string, Value> object_;
};

const char* kind_name(Value::Kind kind);

}  // namespace ismpc::json
