#pragma once
// The run-log columns of a row, derived from its field list (usv/record/row_fields.hpp):
// every field but the stamps (sim_time_ns and tick lead every topic table) and the lists
// (a std::vector field is a child table of its own), a PointRow field as the two columns
// <name>_x_m, <name>_y_m. Integers, enums and booleans are
// INTEGER NOT NULL, doubles REAL (NULL allowed), text TEXT NOT NULL.

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "usv/record/row_fields.hpp"
#include "usv/record/sqlite.hpp"

namespace usv::record::columns {

template <class T>
struct IsList : std::false_type {};
template <class T>
struct IsList<std::vector<T>> : std::true_type {};

inline bool isStamp(const char* name) {
  return std::strcmp(name, "sim_time_ns") == 0 || std::strcmp(name, "tick") == 0;
}

struct Column {
  std::string name;
  const char* sql_type;
};

template <class T>
void describe(std::vector<Column>& out, const std::string& name, const T&) {
  if constexpr (IsList<T>::value) {
    return;
  } else if constexpr (std::is_same_v<T, PointRow>) {
    out.push_back({name + "_x_m", "REAL"});
    out.push_back({name + "_y_m", "REAL"});
  } else if constexpr (std::is_same_v<T, double>) {
    out.push_back({name, "REAL"});
  } else if constexpr (std::is_same_v<T, std::string>) {
    out.push_back({name, "TEXT NOT NULL"});
  } else {
    static_assert(std::is_integral_v<T>, "a run-log column is an integer, a double, text or a point");
    out.push_back({name, "INTEGER NOT NULL"});
  }
}

/// The row's columns after the stamps, in order.
template <class Row>
std::vector<Column> of() {
  std::vector<Column> out;
  const Row row{};
  visitFields(row, [&](const char* name, const auto& member) {
    if (!isStamp(name)) describe(out, name, member);
  });
  return out;
}

/// "a, b, c": the column names, for SELECT.
template <class Row>
std::string names() {
  std::string text;
  for (const Column& c : of<Row>()) text += (text.empty() ? "" : ", ") + c.name;
  return text;
}

/// "a INTEGER NOT NULL, b REAL": the column definitions, for CREATE TABLE.
template <class Row>
std::string definitions() {
  std::string text;
  for (const Column& c : of<Row>()) text += (text.empty() ? "" : ", ") + c.name + " " + c.sql_type;
  return text;
}

/// Binds the row's columns from parameter `at` on; returns the next free parameter.
template <class Row>
int bind(Statement& s, int at, const Row& row) {
  visitFields(row, [&](const char* name, const auto& v) {
    using T = std::decay_t<decltype(v)>;
    if (isStamp(name)) return;
    if constexpr (IsList<T>::value) {
      return;
    } else if constexpr (std::is_same_v<T, PointRow>) {
      s.bind(at++, v.x_m);
      s.bind(at++, v.y_m);
    } else if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::string>) {
      s.bind(at++, v);
    } else {
      s.bind(at++, static_cast<std::int64_t>(v));
    }
  });
  return at;
}

/// Reads the row's columns from result column `at` on; returns the next column.
template <class Row>
int decode(const Statement& s, int at, Row& row) {
  visitFields(row, [&](const char* name, auto& v) {
    using T = std::decay_t<decltype(v)>;
    if (isStamp(name)) return;
    if constexpr (IsList<T>::value) {
      return;
    } else if constexpr (std::is_same_v<T, PointRow>) {
      v.x_m = s.real(at++);
      v.y_m = s.real(at++);
    } else if constexpr (std::is_same_v<T, double>) {
      v = s.real(at++);
    } else if constexpr (std::is_same_v<T, std::string>) {
      v = s.text(at++);
    } else if constexpr (std::is_same_v<T, bool>) {
      v = s.integer(at++) != 0;
    } else {
      v = static_cast<T>(s.integer(at++));
    }
  });
  return at;
}

}  // namespace usv::record::columns
