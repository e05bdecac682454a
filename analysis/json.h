#pragma once
#include <string>
#include <utility>
#include <vector>

namespace granwave::analysis {

/// A minimal JSON value (object keys keep their order); NaN and ±inf are written as null.
class Json {
 public:
  enum class Type { null, boolean, number, string, array, object };
  Json() = default;
  Json(bool v) : type_(Type::boolean), bool_(v) {}
  Json(double v) : type_(Type::number), number_(v) {}
  Json(int v) : Json(static_cast<double>(v)) {}
  Json(long v) : Json(static_cast<double>(v)) {}
  Json(unsigned long v) : Json(static_cast<double>(v)) {}
  Json(const char* v) : type_(Type::string), string_(v) {}
  Json(std::string v) : type_(Type::string), string_(std::move(v)) {}
  static Json object();
  static Json array();
  /// An array of numbers.
  static Json numbers(const std::vector<double>& v);
  /// Adds (or replaces) a member of an object; returns *this.
  Json& set(const std::string& key, Json value);
  /// Appends to an array; returns *this.
  Json& push(Json value);
  Type type() const { return type_; }
  /// A member of an object (throws std::out_of_range if absent).
  const Json& at(const std::string& key) const;
  bool has(const std::string& key) const;
  /// Pretty-printed JSON text.
  std::string dump(int indent = 2) const;

 private:
  void write(std::string& out, int indent, int depth) const;
  Type type_ = Type::null;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

}  // namespace granwave::analysis
