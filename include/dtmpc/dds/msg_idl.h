#pragma once
// ROS 2 message definitions (.msg) to DDS IDL, the way rmw_cyclonedds_cpp puts them on the wire
// (docs/ros2.md): the type pkg/msg/Name becomes the struct pkg::msg::dds_::Name_, every
// field keeps its order and maps to the IDL type of the same size, constants go into a module
// Name_Constants beside the struct. dtmpc's build generates its IDL from the .msg files with this
// (dtmpc_msg2idl), so the ROS 2 package src/dds/dtmpc_msgs and the types dtmpc compiles cannot
// drift apart.
//
// Supported .msg syntax (the rosidl grammar that matters on the wire): fields `TYPE NAME
// [DEFAULT]`, constants `TYPE NAME=VALUE`, comments from '#', types `bool byte char float32 float64
// int8 uint8 int16 uint16 int32 uint32 int64 uint64 string wstring`, bounded strings `string<=N`,
// message types `Name` (same package) or `pkg/Name`, arrays `T[]` (sequence<T>), `T[N]` (T name[N])
// and `T[<=N]` (sequence<T, N>). Default values do not travel and are dropped.

#include <stdexcept>
#include <string>
#include <vector>

namespace dtmpc::dds {

/// A .msg file that does not follow the grammar; what() is "<pkg>/msg/<Name>.msg:<line>: <reason>".
struct MsgParseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MsgField {
  enum class Array { kNone, kUnbounded, kFixed, kBounded };
  std::string type;  ///< a primitive ("float64", "string") or "pkg/Name"
  std::string name;
  int string_bound = 0;  ///< string<=N: N; 0 unbounded
  Array array = Array::kNone;
  int array_size = 0;  ///< kFixed: N, kBounded: the bound
};

struct MsgConstant {
  std::string type;  ///< a primitive
  std::string name;
  std::string value;  ///< as written (strings with their quotes)
};

struct MsgSpec {
  std::string package;
  std::string name;
  std::vector<MsgField> fields;
  std::vector<MsgConstant> constants;
};

/// Parses the text of `<package>/msg/<name>.msg`. Throws MsgParseError naming the line.
MsgSpec parse_msg(const std::string& package, const std::string& name, const std::string& text);

/// The IDL of one message: include guard, #include of every message type it uses
/// ("pkg/msg/Name.idl"), the constants module and the struct pkg::msg::dds_::Name_.
std::string msg_to_idl(const MsgSpec& spec);

/// The DDS type name ROS 2 gives `pkg/Name`: "pkg::msg::dds_::Name_".
std::string dds_type_name(const std::string& package, const std::string& name);

}  // namespace dtmpc::dds
