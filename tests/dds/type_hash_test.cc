// RIHS01 type hashes (dds/type_hash.h) against hashes ROS 2's own generator
// (rosidl_generator_type_description) produced for standard messages, as they appear in rosidl's
// generated C code (the *__EXPECTED_HASH constants of idl__description.c) and in ROS 2 tools'
// output: std_msgs/String and Header, builtin_interfaces/Time, and the standard types dtmpc
// publishes and reads, computed from the definitions in src/dds/ros_interfaces. A field renamed,
// retyped, reordered or missing there changes the hash, and the test fails.

#include "dtmpc/dds/type_hash.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace dtmpc::dds {
namespace {

/// Every .msg under `root` (<package>/msg/<Name>.msg), by "pkg/Name".
MsgSpecs load_all(const std::filesystem::path& root) {
  MsgSpecs specs;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    const std::filesystem::path& file = entry.path();
    if (file.extension() != ".msg") continue;
    std::ifstream in(file);
    std::ostringstream text;
    text << in.rdbuf();
    const std::string package = file.parent_path().parent_path().filename().string();
    specs[package + "/" + file.stem().string()] =
        parse_msg(package, file.stem().string(), text.str());
  }
  return specs;
}

TEST(TypeHash, StringMatchesRosidlBothTextAndHash) {
  MsgSpecs specs;
  specs["std_msgs/String"] = parse_msg("std_msgs", "String", "string data\n");
  EXPECT_EQ(type_description_json("std_msgs/String", specs),
            "{\"type_description\": {\"type_name\": \"std_msgs/msg/String\", \"fields\": "
            "[{\"name\": \"data\", \"type\": {\"type_id\": 17, \"capacity\": 0, "
            "\"string_capacity\": 0, \"nested_type_name\": \"\"}}]}, "
            "\"referenced_type_descriptions\": []}");
  EXPECT_EQ(rihs01_type_hash("std_msgs/String", specs),
            "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18");
}

TEST(TypeHash, StandardTypesOfRosInterfacesMatchRosidl) {
  const MsgSpecs specs = load_all(DTMPC_ROS_INTERFACES_DIR);
  const std::pair<const char*, const char*> expected[] = {
      {"builtin_interfaces/Time",
       "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197"},
      {"std_msgs/Header",
       "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01"},
      {"geometry_msgs/Point",
       "RIHS01_6963084842a9b04494d6b2941d11444708d892da2f4b09843b9c43f42a7f6881"},
      // Defaults (w 1) are not hashed.
      {"geometry_msgs/Quaternion",
       "RIHS01_8a765f66778c8ff7c8ab94afcc590a2ed5325a1d9a076ffff38fbce36f458684"},
      {"geometry_msgs/Vector3",
       "RIHS01_cc12fe83e4c02719f1ce8070bfd14aecd40f75a96696a67a2a1f37f7dbb0765d"},
      {"geometry_msgs/PoseStamped",
       "RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8"},
      // Published: the paths; read: odometry (fixed arrays); the markers (bool, uint8[],
      // sequences of messages, constants, which are not hashed).
      {"nav_msgs/Path", "RIHS01_1957a5bb3cee5da65c4e52e52b65a93df227efce4c20f8458b36e73066ca334b"},
      {"nav_msgs/Odometry",
       "RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0"},
      {"visualization_msgs/Marker",
       "RIHS01_45b13ccf791f225962bf74e746f9644518855d783a6f42ba0cc14fde2b4f3ce0"},
  };
  for (const auto& [type, hash] : expected) {
    EXPECT_EQ(rihs01_type_hash(type, specs), hash) << type;
  }
}

TEST(TypeHash, EveryFieldPropertyEntersTheHash) {
  MsgSpecs specs;
  const auto hash = [&](const std::string& text) {
    specs["demo_msgs/Thing"] = parse_msg("demo_msgs", "Thing", text);
    return rihs01_type_hash("demo_msgs/Thing", specs);
  };
  const std::string base = hash("float64 x\nstring name\n");
  EXPECT_NE(hash("float64 y\nstring name\n"), base);                              // a field's name
  EXPECT_NE(hash("float32 x\nstring name\n"), base);                              // its type
  EXPECT_NE(hash("string name\nfloat64 x\n"), base);                              // the order
  EXPECT_NE(hash("float64[3] x\nstring name\n"), base);                           // an array
  EXPECT_NE(hash("float64 x\nstring<=8 name\n"), base);                           // a bound
  EXPECT_EQ(hash("float64 x 2.5  # a comment\nstring name\nint32 K=1\n"), base);  // not these
  // char is rosidl's uint8 (rosidl_adapter maps it before hashing).
  EXPECT_EQ(hash("char c\n"), hash("uint8 c\n"));
}

TEST(TypeHash, UnknownNestedTypeIsNamed) {
  MsgSpecs specs;
  specs["demo_msgs/Thing"] = parse_msg("demo_msgs", "Thing", "Part part\n");
  try {
    rihs01_type_hash("demo_msgs/Thing", specs);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("demo_msgs/Part"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dtmpc::dds
