#include "usv/json/writer.hpp"

#include <cmath>
#include <cstdio>

namespace usv::json {

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  return out;
}

void Writer::newline() {
  if (layout_ == Layout::kPretty) out_ += "\n" + std::string(2 * first_in_scope_.size(), ' ');
}

void Writer::separate() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_in_scope_.empty()) {
    if (!first_in_scope_.back()) out_ += ",";
    first_in_scope_.back() = false;
    newline();
  }
}

Writer& Writer::raw(const std::string& text) {
  separate();
  out_ += text;
  return *this;
}

Writer& Writer::open(const char* bracket) {
  raw(bracket);
  first_in_scope_.push_back(true);
  return *this;
}

Writer& Writer::close(const char* bracket) {
  const bool empty = first_in_scope_.back();
  first_in_scope_.pop_back();
  if (!empty) newline();
  out_ += bracket;
  return *this;
}

Writer& Writer::beginObject() { return open("{"); }
Writer& Writer::endObject() { return close("}"); }
Writer& Writer::beginArray() { return open("["); }
Writer& Writer::endArray() { return close("]"); }

Writer& Writer::key(const std::string& name) {
  raw("\"" + escape(name) + (layout_ == Layout::kPretty ? "\": " : "\":"));
  after_key_ = true;
  return *this;
}

Writer& Writer::value(const std::string& text) { return raw("\"" + escape(text) + "\""); }

Writer& Writer::value(double number) {
  if (!std::isfinite(number)) return null();
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", number);
  return raw(text);
}

Writer& Writer::value(std::optional<double> number) { return number ? value(*number) : null(); }

Writer& Writer::value(long long number) { return raw(std::to_string(number)); }

Writer& Writer::value(unsigned long long number) { return raw(std::to_string(number)); }

Writer& Writer::value(bool flag) { return raw(flag ? "true" : "false"); }

Writer& Writer::exact(double number) {
  if (std::isnan(number)) return value("NaN");
  if (std::isinf(number)) return value(number > 0 ? "Infinity" : "-Infinity");
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", number);
  return raw(text);
}

Writer& Writer::fixed(double number, int decimals) {
  if (!std::isfinite(number)) return null();
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", decimals, number);
  return raw(text);
}

Writer& Writer::null() { return raw("null"); }

Writer& Writer::embed(const std::string& json_text) { return raw(json_text); }

}  // namespace usv::json
