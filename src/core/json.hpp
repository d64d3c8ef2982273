#pragma once
// A minimal JSON value for the machine-readable outputs (info, selftest, bench, metrics).
// Objects keep insertion order so output is stable and diffable. Non-finite numbers are
// written as null: stinr never prints NaN into an output.
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace stinr {

class Json {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::Bool), b_(b) {}
  Json(double d) : type_(Type::Number), d_(d) {}
  Json(int i) : type_(Type::Number), d_(i) {}
  Json(long i) : type_(Type::Number), d_(double(i)) {}
  Json(long long i) : type_(Type::Number), d_(double(i)) {}
  Json(unsigned long i) : type_(Type::Number), d_(double(i)) {}
  Json(unsigned i) : type_(Type::Number), d_(i) {}
  Json(const char* s) : type_(Type::String), s_(s) {}
  Json(std::string s) : type_(Type::String), s_(std::move(s)) {}
  static Json array() { Json j; j.type_ = Type::Array; return j; }
  static Json object() { Json j; j.type_ = Type::Object; return j; }

  Json& push(Json v);                                 // arrays
  Json& set(const std::string& key, Json v);          // objects; replaces an existing key
  std::string dump(int indent = 2) const;

  // Reading back what dump() wrote (and any standard JSON): BadInput naming `what` and the
  // offset of the first error. Strings keep \uXXXX escapes below 0x80 only (stinr writes no others).
  static Json parse(const std::string& text, const std::string& what = "JSON");
  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::Null; }
  // The value, or `fallback` when this is not a number (null: a non-finite number written out).
  double number(double fallback = 0) const { return type_ == Type::Number ? d_ : fallback; }
  const std::string& str() const { return s_; }
  bool boolean() const { return type_ == Type::Bool && b_; }
  const std::vector<Json>& items() const { return items_; }
  const std::vector<std::pair<std::string, Json>>& fields() const { return fields_; }
  // An object's field, or a null value when absent (or this is not an object).
  const Json& operator[](const std::string& key) const;
  bool has(const std::string& key) const;

 private:
  void write(std::string& out, int indent, int depth) const;
  Type type_ = Type::Null;
  bool b_ = false;
  double d_ = 0;
  std::string s_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> fields_;
};

}  // namespace stinr
