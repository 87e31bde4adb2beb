#pragma once
// The RIHS01 type hash of a ROS 2 message type (REP 2011, ROS 2 Iron and later), from the same
// .msg definitions the IDL is generated from (dds/msg_idl.h). rmw_cyclonedds_cpp and
// rmw_fastrtps_cpp put it into every endpoint's user data as "typehash=RIHS01_<hex>;", and ROS 2
// tools show it (`ros2 topic info -v`); Humble ignores it.
//
// The hash is the SHA-256 of the type description as rosidl_generator_type_description writes it:
// the JSON text (Python's json.dumps with separators ", " and ": ", keys in this order, no
// default values)
//   {"type_description": D(T), "referenced_type_descriptions": [D(U) for every message type U
//    T uses, directly or through others, sorted by name]}
// with D(T) = {"type_name": "pkg/msg/Name", "fields": [{"name": ..., "type": {"type_id": ...,
// "capacity": ..., "string_capacity": ..., "nested_type_name": ...}}, ...]}. type_id is
// type_description_interfaces/FieldType's: the element type's id (char counts as uint8, as
// rosidl_adapter maps it) plus 48 for a fixed array, 96 for a bounded and 144 for an unbounded
// sequence; capacity is the array size or sequence bound, string_capacity a string's bound,
// nested_type_name the message type's "pkg/msg/Name" ("" otherwise). Constants and comments do not
// enter the hash; an empty message has rosidl's placeholder field
// `uint8 structure_needs_at_least_one_member`.

#include <map>
#include <string>
#include <string_view>

#include "dtmpc/dds/msg_idl.h"

namespace dtmpc::dds {

/// The message definitions a hash may refer to, by "pkg/Name" (MsgField::type).
using MsgSpecs = std::map<std::string, MsgSpec>;

/// The JSON text hashed for `type` ("pkg/Name"). Throws std::invalid_argument naming the first
/// type that is not among `specs`.
std::string type_description_json(const std::string& type, const MsgSpecs& specs);

/// "RIHS01_" + the lowercase hex SHA-256 of type_description_json(type, specs).
std::string rihs01_type_hash(const std::string& type, const MsgSpecs& specs);

/// The RIHS01 hash of the type dtmpc exchanges whose DDS type name is `dds_type_name`
/// ("nav_msgs::msg::dds_::Path_"), computed by the build from src/dds/dtmpc_msgs and
/// src/dds/ros_interfaces (dtmpc_msg2idl); nullptr for a type not among them.
const char* known_type_hash(std::string_view dds_type_name);

}  // namespace dtmpc::dds
