#pragma once
// The fields of every IDL type (idl/usv.idl), in IDL order, with the names of
// docs/topics.md (the unit is the name's suffix). usv_topic's JSON lines (json.cpp) and the
// recorder's message-to-row copy (copyFields below, paired with usv/record/row_fields.hpp)
// are derived from these lists.
//
// MessageFields<Msg>::visit(message, f) calls f(name, value) for every field. Its
// specialisations are generated from the IDL at build time (idl/generate_fields.py, into
// the build tree's usv/dds/message_fields.generated.hpp); this header adds what uses them.

#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "usv/dds/message_fields.generated.hpp"
#include "usv/idl/usv.h"

namespace usv::dds {

template <class Msg>
struct MessageFields;  // specialised for every IDL struct in message_fields.generated.hpp

/// Calls f(name, value) for every field of the message, in IDL order.
template <class Msg, class Visit>
void visitFields(const Msg& message, Visit&& f) {
  MessageFields<Msg>::visit(message, f);
}

template <class Msg, class Plain>
void copyFields(const Msg& message, Plain& plain);

namespace detail {

template <class T, class = void>
struct HasFields : std::false_type {};
template <class T>
struct HasFields<T, std::void_t<decltype(sizeof(MessageFields<T>))>> : std::true_type {};

template <class T>
struct IsList : std::false_type {};
template <class T>
struct IsList<std::vector<T>> : std::true_type {};

template <class T>
struct IsBoundedString : std::false_type {};
template <std::size_t N>
struct IsBoundedString<eprosima::fastrtps::fixed_string<N>> : std::true_type {};

// Every pair of a message field's and a plain member's types is compiled (the pairing is
// by position at run time); only the pairs below are ever copied.
template <class Target, class Value>
void copyValue(Target& target, const Value& value) {
  if constexpr (std::is_same_v<Target, std::string> && IsBoundedString<Value>::value) {
    target = value.to_string();
  } else if constexpr (std::is_arithmetic_v<Target> && (std::is_arithmetic_v<Value> || std::is_enum_v<Value>)) {
    target = static_cast<Target>(value);
  } else if constexpr (IsList<Target>::value && IsList<Value>::value) {
    target.clear();
    target.reserve(value.size());
    for (const auto& item : value) copyValue(target.emplace_back(), item);
  } else if constexpr (std::is_class_v<Target> && !std::is_same_v<Target, std::string> && !IsList<Target>::value &&
                       HasFields<Value>::value) {
    copyFields(value, target);  // a nested struct (a point) into its plain twin
  } else {
    throw std::logic_error("a field of the message and of its plain struct have different kinds");
  }
}

}  // namespace detail

/// Copies the message into a plain struct with a field list of its own (visitFields(plain,
/// f) calls f(name, member), e.g. usv/record/row_fields.hpp). The two lists pair up in
/// order; the plain struct may end with fields the message lacks, and lack fields the
/// message has at its end. Throws std::logic_error when the lists disagree on a name.
template <class Msg, class Plain>
void copyFields(const Msg& message, Plain& plain) {
  std::size_t index = 0;
  visitFields(message, [&](const char* name, const auto& value) {
    std::size_t at = 0;
    visitFields(plain, [&](const char* plain_name, auto& member) {
      if (at++ != index) return;
      if (std::strcmp(name, plain_name) != 0) {
        throw std::logic_error(std::string("field lists disagree: message field ") + name + ", plain field " +
                               plain_name);
      }
      detail::copyValue(member, value);
    });
    ++index;
  });
}

}  // namespace usv::dds
