#include "analysis/json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace granwave::analysis {

Json Json::object() {
  Json j;
  j.type_ = Type::object;
  return j;
}

Json Json::array() {
  Json j;
  j.type_ = Type::array;
  return j;
}

Json Json::numbers(const std::vector<double>& v) {
  Json j = array();
  for (double x : v) j.push(x);
  return j;
}

Json& Json::set(const std::string& key, Json value) {
  if (type_ != Type::object) throw std::logic_error("Json::set on a non-object");
  for (auto& m : members_)
    if (m.first == key) {
      m.second = std::move(value);
      return *this;
    }
  members_.emplace_back(key, std::move(value));
  return *this;
}

Json& Json::push(Json value) {
  if (type_ != Type::array) throw std::logic_error("Json::push on a non-array");
  items_.push_back(std::move(value));
  return *this;
}

const Json& Json::at(const std::string& key) const {
  for (const auto& m : members_)
    if (m.first == key) return m.second;
  throw std::out_of_range("Json: no key '" + key + "'");
}

bool Json::has(const std::string& key) const {
  for (const auto& m : members_)
    if (m.first == key) return true;
  return false;
}

namespace {
void escape(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
}
}  // namespace

void Json::write(std::string& out, int indent, int depth) const {
  const std::string pad = indent > 0 ? "\n" + std::string(std::size_t(indent * (depth + 1)), ' ') : "";
  const std::string end = indent > 0 ? "\n" + std::string(std::size_t(indent * depth), ' ') : "";
  switch (type_) {
    case Type::null: out += "null"; break;
    case Type::boolean: out += bool_ ? "true" : "false"; break;
    case Type::number: {
      if (!std::isfinite(number_)) {
        out += "null";
      } else {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.12g", number_);
        out += buf;
      }
      break;
    }
    case Type::string: escape(out, string_); break;
    case Type::array: {
      // Arrays of scalars stay on one line.
      const bool flat = std::all_of(items_.begin(), items_.end(), [](const Json& j) {
        return j.type_ != Type::array && j.type_ != Type::object;
      });
      out += '[';
      for (std::size_t i = 0; i < items_.size(); ++i) {
        if (i) out += flat ? ", " : ",";
        if (!flat) out += pad;
        items_[i].write(out, indent, depth + 1);
      }
      if (!flat && !items_.empty()) out += end;
      out += ']';
      break;
    }
    case Type::object: {
      out += '{';
      for (std::size_t i = 0; i < members_.size(); ++i) {
        if (i) out += ',';
        out += pad;
        escape(out, members_[i].first);
        out += indent > 0 ? ": " : ":";
        members_[i].second.write(out, indent, depth + 1);
      }
      if (!members_.empty()) out += end;
      out += '}';
      break;
    }
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  write(out, indent, 0);
  return out;
}

}  // namespace granwave::analysis
