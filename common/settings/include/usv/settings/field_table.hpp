#pragma once
// The field table of a library's settings struct: for every setting a scenario file may
// give, its key as written in the YAML, its unit, its allowed range, one doc line and where
// it lives in the struct. The default is the struct's own (a default-constructed struct),
// so each setting is declared once: its field in the struct, its row in the table. The
// scenario loader reads and checks the settings from the table, usv_scenario prints them,
// and a unit test holds docs/scenario.md's settings table to it.

#include <cmath>
#include <cstddef>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace usv::settings {

/// An interval of allowed values, as the loader's messages and the docs write it.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;

  static Range atLeast(double v) { return {v, std::numeric_limits<double>::infinity(), true, true}; }
  static Range above(double v) { return {v, std::numeric_limits<double>::infinity(), false, true}; }
  static Range closed(double lo, double hi) { return {lo, hi, true, true}; }
  /// (lo, hi]: a positive quantity with a sane upper end.
  static Range aboveUpTo(double lo, double hi) { return {lo, hi, false, true}; }
  static Range any() { return {}; }

  bool contains(double v) const {
    const bool above_min = min_inclusive ? v >= min : v > min;
    const bool below_max = max_inclusive ? v <= max : v < max;
    return above_min && below_max;
  }
  /// "(0, 10000]", "[1, +inf)".
  std::string describe() const {
    std::ostringstream out;
    out.precision(12);  // 1000000, not 1e+06
    out << (min_inclusive ? "[" : "(");
    if (std::isinf(min))
      out << "-inf";
    else
      out << min;
    out << ", ";
    if (std::isinf(max))
      out << "+inf";
    else
      out << max;
    out << (max_inclusive && !std::isinf(max) ? "]" : ")");
    return out.str();
  }
};

/// How a value in the file becomes the struct's: the files speak degrees (keys ending in
/// _deg), the code radians, converted once, at load. kByFunctions: the field's own pair
/// (Field::to_struct, Field::to_file), e.g. a heading wrapped to (-pi, pi].
enum class Conversion { kNone, kDegreesToRadians, kByFunctions };

/// A number as docs/scenario.md and usv_scenario write it: 12 significant digits, so that
/// a default stored in radians reads back as the degrees it was written in.
inline std::string formatNumber(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

/// One setting of the struct Settings.
template <class Settings>
struct Field {
  /// The key inside the settings' section of the file; "u_array.a_m" is a_m in the nested
  /// mapping u_array.
  const char* key = "";
  const char* unit = "";  // as docs/scenario.md writes it ("m", "s", "deg", "1/s"); "" for none
  const char* doc = "";   // one line: what the setting does
  /// A number: its place in the struct and its range (in the file's unit).
  double& (*number)(Settings&) = nullptr;
  Range range;
  Conversion conversion = Conversion::kNone;
  /// A choice among names: the names, in the order of the enum's values, and the access.
  std::vector<const char*> choices;
  std::size_t (*get_choice)(const Settings&) = nullptr;
  void (*set_choice)(Settings&, std::size_t) = nullptr;
  /// A yes-or-no setting: its place in the struct (YAML true/false).
  bool& (*flag)(Settings&) = nullptr;
  /// A condition beyond `range` that the loader checks once every setting is read (Eq. 15's
  /// bound, an order between two settings); docs/scenario.md writes it after the range.
  const char* range_note = nullptr;
  /// Conversion::kByFunctions: the file's value to the struct's and back.
  double (*to_struct)(double) = nullptr;
  double (*to_file)(double) = nullptr;
  /// The default is derived at load from other settings when the file does not give one:
  /// how, as docs/scenario.md writes it (the struct's own default is then not used).
  const char* derived_default = nullptr;
  /// The file must give it (a vortex's radius): the struct's default is never used.
  bool required = false;

  bool isChoice() const { return !choices.empty(); }
  bool isFlag() const { return flag != nullptr; }
  /// A number, which has a range and a unit conversion.
  bool isNumber() const { return !isChoice() && !isFlag(); }

  /// The file's value as the struct holds it.
  double toStruct(double file_value) const {
    if (conversion == Conversion::kByFunctions) return to_struct(file_value);
    return conversion == Conversion::kDegreesToRadians ? file_value * kPi / 180.0 : file_value;
  }
  double toFile(double struct_value) const {
    if (conversion == Conversion::kByFunctions) return to_file(struct_value);
    return conversion == Conversion::kDegreesToRadians ? struct_value * 180.0 / kPi : struct_value;
  }

  /// The value in `s`, in the file's unit (a choice by its name).
  std::string valueText(const Settings& s) const {
    if (isChoice()) return choices.at(get_choice(s));
    if (isFlag()) return flag(const_cast<Settings&>(s)) ? "true" : "false";  // read only
    return formatNumber(toFile(number(const_cast<Settings&>(s))));           // read only
  }
  /// The allowed values as docs/scenario.md's range column writes them.
  std::string rangeText() const {
    std::string text;
    if (isChoice()) {
      for (const char* name : choices) text += (text.empty() ? "" : ", ") + std::string(name);
    } else if (isFlag()) {
      text = "true/false";
    } else {
      text = range.describe();
    }
    return range_note ? text + ", " + range_note : text;
  }
  /// The default as docs/scenario.md's default column writes it.
  std::string defaultText() const {
    if (required) return "required";
    return derived_default ? std::string(derived_default) : valueText(Settings{});
  }

 private:
  static constexpr double kPi = 3.14159265358979323846;
};

template <class Settings>
using FieldTable = std::vector<Field<Settings>>;

/// A number setting: key, unit, range, its place in the struct, doc line.
template <class Settings>
Field<Settings> numberField(const char* key, const char* unit, Range range, double& (*at)(Settings&), const char* doc,
                            Conversion conversion = Conversion::kNone) {
  Field<Settings> f;
  f.key = key;
  f.unit = unit;
  f.doc = doc;
  f.number = at;
  f.range = range;
  f.conversion = conversion;
  return f;
}

/// A choice among names, in the order of the enum's values.
template <class Settings>
Field<Settings> choiceField(const char* key, std::vector<const char*> names, std::size_t (*get)(const Settings&),
                            void (*set)(Settings&, std::size_t), const char* doc) {
  Field<Settings> f;
  f.key = key;
  f.choices = std::move(names);
  f.get_choice = get;
  f.set_choice = set;
  f.doc = doc;
  return f;
}

/// A yes-or-no setting: key, its place in the struct, doc line.
template <class Settings>
Field<Settings> flagField(const char* key, bool& (*at)(Settings&), const char* doc) {
  Field<Settings> f;
  f.key = key;
  f.flag = at;
  f.doc = doc;
  return f;
}

/// The field converted by its own pair of functions (Conversion::kByFunctions).
template <class Settings>
Field<Settings> convertedBy(Field<Settings> f, double (*to_struct)(double), double (*to_file)(double)) {
  f.conversion = Conversion::kByFunctions;
  f.to_struct = to_struct;
  f.to_file = to_file;
  return f;
}

/// The field with a condition beyond its range (Field::range_note).
template <class Settings>
Field<Settings> withNote(Field<Settings> f, const char* range_note) {
  f.range_note = range_note;
  return f;
}

/// The field the file must give (Field::required).
template <class Settings>
Field<Settings> requiredField(Field<Settings> f) {
  f.required = true;
  return f;
}

/// One line per setting, "  section.key = value unit  # doc".
template <class Settings>
void printSettings(std::ostream& out, const std::string& section, const FieldTable<Settings>& fields,
                   const Settings& s) {
  for (const Field<Settings>& f : fields) {
    out << "  " << section << "." << f.key << " = " << f.valueText(s) << (*f.unit ? " " : "") << f.unit << "  # "
        << f.doc << "\n";
  }
}

}  // namespace usv::settings
