#pragma once
// The fields of every run-log row, in the order of its IDL type (idl/usv.idl; names as in
// docs/topics.md, the unit in the name's suffix), then the row's own. The run log's
// columns, binds and decoding (log.cpp, log_reader.cpp), and so its CSV export, are derived
// from these lists; the recorder copies a message into its row by pairing them, in order,
// with the message's list (usv/dds/topic_fields.hpp; tests/unit/topic_fields_test.cpp
// checks that the two agree).
//
// RowFields<Row>::visit(row, f) calls f(name, member) for every field; a PointRow member
// is one field (its columns are <name>_x_m, <name>_y_m), a list one field (its rows are in
// a child table: a path's waypoints in planned_path_point, a map's obstacle lists in
// obstacle, a shape's vertices in obstacle_vertex). The specialisations are generated from
// the IDL at build time (idl/generate_fields.py, into the build tree's
// usv/record/row_fields.generated.hpp).

#include <type_traits>

#include "usv/record/row_fields.generated.hpp"
#include "usv/record/rows.hpp"

namespace usv::record {

template <class Row>
struct RowFields;  // specialised for every row in row_fields.generated.hpp

/// Calls f(name, member) for every field of the row (const or not), in IDL order.
template <class Row, class Visit>
void visitFields(Row& row, Visit&& f) {
  RowFields<std::remove_const_t<Row>>::visit(row, f);
}

}  // namespace usv::record
