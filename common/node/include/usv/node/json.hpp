#pragma once
// A small JSON writer for result files: objects, arrays, strings, numbers (non-finite
// numbers are written as null, since JSON has no NaN or infinity), booleans.

#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace usv::node {

class JsonWriter {
 public:
  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  JsonWriter& key(const std::string& name);
  JsonWriter& value(const std::string& text);
  JsonWriter& value(const char* text) { return value(std::string(text)); }
  JsonWriter& value(double number);
  JsonWriter& value(std::optional<double> number);
  JsonWriter& value(long long number);
  JsonWriter& value(unsigned long long number);
  JsonWriter& value(int number) { return value(static_cast<long long>(number)); }
  JsonWriter& value(unsigned number) { return value(static_cast<unsigned long long>(number)); }
  JsonWriter& value(unsigned long number) { return value(static_cast<unsigned long long>(number)); }
  JsonWriter& value(bool flag);
  JsonWriter& null();
  template <class T>
  JsonWriter& field(const std::string& name, const T& v) { return key(name).value(v); }

  std::string str() const { return out_.str() + "\n"; }

 private:
  void separate();
  void newline();
  std::ostringstream out_;
  std::vector<bool> first_in_scope_;
  bool after_key_ = false;
};

/// Writes the text to path atomically (temporary file, then rename). Throws on failure.
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace usv::node
