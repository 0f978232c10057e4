// usv::json::Writer: the layouts, the number forms and embedded JSON text.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "usv/json/writer.hpp"

namespace {

using usv::json::Layout;
using usv::json::Writer;

TEST(JsonWriter, CompactHasNoWhiteSpace) {
  Writer j(Layout::kCompact);
  j.beginObject().field("kind", "valid").field("written", true).key("keys").beginArray().value(1).value(2);
  j.endArray().endObject();
  EXPECT_EQ(j.str(), R"({"kind":"valid","written":true,"keys":[1,2]})");
}

TEST(JsonWriter, PrettyIndentsAndEndsWithALineBreak) {
  Writer j;
  j.beginObject().field("orders", 3).key("empty").beginObject().endObject().endObject();
  EXPECT_EQ(j.str(), "{\n  \"orders\": 3,\n  \"empty\": {}\n}\n");
}

TEST(JsonWriter, NumberForms) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Writer j(Layout::kCompact);
  j.beginArray().value(0.1 + 0.2).value(nan).value(-inf).exact(0.1 + 0.2).exact(nan).exact(-inf);
  j.fixed(2.0 / 3.0, 3).fixed(inf, 3).value(std::optional<double>{}).endArray();
  EXPECT_EQ(j.str(), R"([0.3,null,null,0.30000000000000004,"NaN","-Infinity",0.667,null,null])");
}

TEST(JsonWriter, EmbedsJsonTextAsAValue) {
  Writer compact(Layout::kCompact);
  compact.beginObject().key("command").embed(R"({"vessel_id":1})").key("map").embed("null").endObject();
  EXPECT_EQ(compact.str(), R"({"command":{"vessel_id":1},"map":null})");
  Writer pretty;
  pretty.beginArray().embed(R"({"a":1})").embed("[2]").endArray();
  EXPECT_EQ(pretty.str(), "[\n  {\"a\":1},\n  [2]\n]\n");
}

TEST(JsonWriter, EscapesStrings) {
  Writer j(Layout::kCompact);
  j.beginObject().field("path", "a \"b\"\\c\n\x01").endObject();
  EXPECT_EQ(j.str(), R"({"path":"a \"b\"\\c\n\u0001"})");
}

}  // namespace
