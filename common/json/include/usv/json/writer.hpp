#pragma once
// The one JSON writer of the project: objects, arrays, strings, numbers, booleans, in
// either of two layouts. Pretty (result files): two-space indent, "key": value, a final
// line break. Compact (usv_topic lines, the viewer's feed): no white space at all.
// Numbers: value(double) writes 10 significant digits and null for NaN and infinity (JSON
// has neither); exact() writes 17 digits (reads back to the same double) and non-finite as
// the strings "NaN", "Infinity", "-Infinity", so that a bad value from a bridge stays
// visible; fixed() writes a set number of decimals (a screen needs no more), null when
// non-finite.

#include <optional>
#include <string>
#include <vector>

namespace usv::json {

/// The text with JSON string escapes (quotes, backslashes, control characters), unquoted.
std::string escape(const std::string& text);

enum class Layout { kPretty, kCompact };

class Writer {
 public:
  explicit Writer(Layout layout = Layout::kPretty) : layout_(layout) {}

  Writer& beginObject();
  Writer& endObject();
  Writer& beginArray();
  Writer& endArray();
  Writer& key(const std::string& name);
  Writer& value(const std::string& text);
  Writer& value(const char* text) { return value(std::string(text)); }
  Writer& value(double number);
  Writer& value(std::optional<double> number);
  Writer& value(long long number);
  Writer& value(unsigned long long number);
  Writer& value(int number) { return value(static_cast<long long>(number)); }
  Writer& value(unsigned number) { return value(static_cast<unsigned long long>(number)); }
  Writer& value(unsigned long number) { return value(static_cast<unsigned long long>(number)); }
  Writer& value(long number) { return value(static_cast<long long>(number)); }
  Writer& value(bool flag);
  Writer& exact(double number);
  Writer& fixed(double number, int decimals);
  Writer& null();
  /// A value already written as JSON text (dds::toJson, another writer's compact text, a
  /// line another process printed), put in as it is: the caller vouches for it.
  Writer& embed(const std::string& json_text);
  template <class T>
  Writer& field(const std::string& name, const T& v) {
    return key(name).value(v);
  }

  /// The text so far; the pretty layout ends it with a line break.
  std::string str() const { return layout_ == Layout::kPretty ? out_ + "\n" : out_; }

 private:
  void separate();
  void newline();
  Writer& raw(const std::string& text);
  Writer& open(const char* bracket);
  Writer& close(const char* bracket);
  Layout layout_;
  std::string out_;
  std::vector<bool> first_in_scope_;
  bool after_key_ = false;
};

}  // namespace usv::json
