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
