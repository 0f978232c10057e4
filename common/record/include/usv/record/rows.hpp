#pragma once
// The rows of the run log: one struct per logged type of idl/usv.idl, field for field, in
// plain C++ types so that this library needs no DDS. Enumerations keep their IDL ordinal
// values (the log's enum_names table spells them). docs/recording.md describes every column;
// row_fields.hpp lists every row's fields (the columns are derived from it).
//
// The row structs (PointRow, VesselStateRow, ..., ShapeRow, ObstacleMapRow) are generated
// from the IDL at build time by idl/generate_fields.py, into the build tree's
// usv/record/rows.generated.hpp; where a row differs from its IDL struct (a default, an
// omitted or added field, enums kept raw) is said in that script's ROWS table.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "usv/record/rows.generated.hpp"

namespace usv::record {

/// A row as read back: where it sits in the log and when it was received.
template <class Row>
struct Logged {
  std::int64_t seq = 0;                     ///< order of receipt over the whole log, from 1
  std::int64_t recv_wall_ns = 0;            ///< recorder's wall clock at receipt, ns since the Unix epoch
  std::optional<std::int64_t> sim_time_ns;  ///< sim time of the row (NULL: not known)
  Row row;
};

}  // namespace usv::record
