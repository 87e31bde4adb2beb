// Golden XCDR1 serialization: a nav_msgs/Path, a visualization_msgs/Marker and a dtmpc_msgs/Object
// with known contents are written by a real DDS writer, taken as serialized data by a reader, and
// compared with the bytes worked out by hand below (encapsulation header, 8-byte alignment of
// doubles relative to the payload as XCDR1 has it — XCDR2 would align them to 4 — sequence
// lengths, string lengths including the terminator). The hand-made bytes are then written as raw
// CDR and read back as typed samples. These bytes are what a ROS 2 node with rmw_cyclonedds_cpp
// exchanges for the same messages (type names, field order and encoding match).

#include <cstring>
#include <string>
#include <vector>

#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include "dtmpc/dds/adapter.h"
#include "dtmpc/dds/qos.h"
#include "dtmpc/dds/ros_views.h"
#include "dtmpc/dds/types.h"
#include "dtmpc/runlog/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

#include "dds/dds_test_util.h"
#include "dtmpc_msgs/msg/Object.h"

namespace dtmpc::dds {

template <>
struct TypeDescriptor<msg::Object> {
  static const dds_topic_descriptor_t* get() { return &dtmpc_msgs_msg_dds__Object__desc; }
};

namespace {

using Bytes = std::vector<uint8_t>;

// Little-endian pieces of a CDR stream.
void u32(Bytes& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void f64(Bytes& b, double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, 8);
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(bits >> (8 * i)));
}
void f32(Bytes& b, float v) {
  uint32_t bits;
  std::memcpy(&bits, &v, 4);
  u32(b, bits);
}
void text(Bytes& b, const char* s) {  // the characters and the terminating NUL
  for (const char* p = s; *p; ++p) b.push_back(static_cast<uint8_t>(*p));
  b.push_back(0);
}
void pad(Bytes& b, size_t n) { b.insert(b.end(), n, 0); }

/// The fixture: a participant on this test's domain with writer and reader of T on `topic`.
/// A participant on the test's own domain. round_trip() writes `sample` with a typed writer and
/// takes it as serialized data (the bytes on the wire, header included), then writes `golden` as
/// serialized data and takes it as a typed sample into *decoded.
class Wire {
 public:
  explicit Wire(dds_domainid_t domain) {
    testing::use_loopback_config();
    participant_ = make_participant(domain);
  }
  /// The bytes on the wire of `sample` (encapsulation header included), as a typed writer on
  /// `topic` sends them.
  template <class T>
  Bytes serialized(const T& sample, const std::string& topic) {
    Writer<T> w(participant_.get(), topic, ros_qos().get());
    Reader<T> r(participant_.get(), topic, ros_qos().get());
    Bytes bytes;
    ddsi_serdata* sd = write_and_take_cdr(w, r, sample, &bytes);
    if (sd != nullptr) ddsi_serdata_unref(sd);
    return bytes;
  }

  template <class T>
  Bytes round_trip(const T& sample, const Bytes& golden, const std::string& topic, T* decoded,
                   QosPtr qos = ros_qos()) {
    Writer<T> w(participant_.get(), topic, qos.get());
    Reader<T> r(participant_.get(), topic, qos.get());
    Bytes bytes;
    ddsi_serdata* sd = write_and_take_cdr(w, r, sample, &bytes);
    if (sd == nullptr) return {};
    dds_sample_info_t info;
    // The hand-made bytes as a serialized sample of the same type, written raw.
    ddsrt_iovec_t iov;
    iov.iov_base = const_cast<uint8_t*>(golden.data());
    iov.iov_len = golden.size();
    ddsi_serdata* raw = ddsi_serdata_from_ser_iov(sd->type, SDK_DATA, 1, &iov, golden.size());
    ddsi_serdata_unref(sd);
    EXPECT_NE(raw, nullptr) << "Cyclone rejected the golden bytes";
    if (raw == nullptr) return bytes;
    check(dds_writecdr(w.entity(), raw), "dds_writecdr");  // takes the reference
    void* out[1] = {decoded};
    EXPECT_TRUE(testing::wait_for(
        [&] { return check(dds_take(r.entity(), out, &info, 1, 1), "dds_take") == 1; }));
    return bytes;
  }

 private:
  /// Writes `sample` once `r` has matched `w` and takes it back from `r` as serialized data: its
  /// bytes into `bytes`, the serdata returned (the caller unrefs it), nullptr if none arrived.
  template <class T>
  static ddsi_serdata* write_and_take_cdr(Writer<T>& w, Reader<T>& r, const T& sample,
                                          Bytes* bytes) {
    EXPECT_TRUE(testing::wait_for([&] { return w.matched() == 1; }));
    w.write(sample);
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    EXPECT_TRUE(testing::wait_for([&] {
      return check(dds_takecdr(r.entity(), &sd, 1, &info, DDS_ANY_STATE), "dds_takecdr") == 1;
    }));
    if (sd == nullptr) return nullptr;
    bytes->resize(ddsi_serdata_size(sd));
    ddsi_serdata_to_ser(sd, 0, bytes->size(), bytes->data());
    return sd;
  }

  Entity participant_;
};

Bytes golden_path() {
  Bytes b = {0x00, 0x01, 0x00, 0x00};  // encapsulation: CDR_LE (XCDR1, little-endian), options 0
  // header                                    payload offset
  u32(b, 1);          // stamp.sec                      0
  u32(b, 500000000);  // stamp.nanosec                  4
  u32(b, 4);          // frame_id length incl. NUL      8
  text(b, "map");     //                               12
  u32(b, 1);          // poses: sequence length        16
  u32(b, 1);          // poses[0].header.stamp.sec     20
  u32(b, 600000000);  // .nanosec                      24
  u32(b, 4);          // .frame_id length              28
  text(b, "map");     //                               32
  pad(b, 4);          // align the double to 8         36
  f64(b, 1.0);        // pose.position.x               40
  f64(b, 2.0);        // .y                            48
  f64(b, 0.0);        // .z                            56
  f64(b, 0.0);        // pose.orientation.x            64
  f64(b, 0.0);        // .y                            72
  f64(b, 0.0);        // .z                            80
  f64(b, 1.0);        // .w                            88 -> 96 bytes of payload
  return b;
}

/// The path golden_path() encodes: stamp 1.5 s, frame "map", one pose at (1, 2) stamped 1.6 s.
void fill_known_path(msg::Path* path) {
  path->header.stamp = {1, 500000000};
  path->header.frame_id = dds_string_dup("map");
  path->poses._buffer = static_cast<geometry_msgs_msg_dds__PoseStamped_*>(
      dds_alloc(sizeof(geometry_msgs_msg_dds__PoseStamped_)));
  path->poses._length = path->poses._maximum = 1;
  path->poses._release = true;
  path->poses._buffer[0] = {{{1, 600000000}, dds_string_dup("map")},
                            {{1.0, 2.0, 0.0}, {0.0, 0.0, 0.0, 1.0}}};
}

TEST(Xcdr1Golden, NavMsgsPath) {
  Wire wire(100);
  OwnedSample<msg::Path> path;
  fill_known_path(path.get());
  OwnedSample<msg::Path> back;
  EXPECT_EQ(wire.round_trip(*path, golden_path(), "rt/dtmpc_test/path", back.get()), golden_path());
  EXPECT_EQ(back->header.stamp.sec, 1);
  EXPECT_EQ(back->header.stamp.nanosec, 500000000u);
  EXPECT_STREQ(back->header.frame_id, "map");
  ASSERT_EQ(back->poses._length, 1u);
  EXPECT_EQ(back->poses._buffer[0].header.stamp.nanosec, 600000000u);
  EXPECT_STREQ(back->poses._buffer[0].header.frame_id, "map");
  EXPECT_EQ(back->poses._buffer[0].pose.position.y, 2.0);
  EXPECT_EQ(back->poses._buffer[0].pose.orientation.w, 1.0);
}

// The check has teeth: the same path written as XCDR2 (what @appendable types or a writer asking
// for XCDR2 produce, and what ROS 2 does not match) has another encapsulation id (and aligns
// doubles to 4 only), and puts a DHEADER (the byte size) before the sequence of structs.
TEST(Xcdr1Golden, Xcdr2EncodingOfThePathDiffers) {
  Wire wire(103);
  OwnedSample<msg::Path> path;
  fill_known_path(path.get());
  QosPtr xcdr2 = ros_qos();
  const dds_data_representation_id_t v2 = DDS_DATA_REPRESENTATION_XCDR2;
  dds_qset_data_representation(xcdr2.get(), 1, &v2);
  Bytes expected = {0x00, 0x07, 0x00, 0x00};  // PLAIN_CDR2_LE
  u32(expected, 1);
  u32(expected, 500000000);
  u32(expected, 4);
  text(expected, "map");
  u32(expected, 76);  // DHEADER: the 76 bytes of the sequence that follow       16
  u32(expected, 1);   // sequence length                                        20
  u32(expected, 1);
  u32(expected, 600000000);
  u32(expected, 4);
  text(expected, "map");                                                  //                  36
  for (double v : {1.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0}) f64(expected, v);  // from 40: no padding
  OwnedSample<msg::Path> back;
  const Bytes bytes =
      wire.round_trip(*path, golden_path(), "rt/dtmpc_test/path2", back.get(), std::move(xcdr2));
  EXPECT_EQ(bytes, expected);
  EXPECT_NE(bytes, golden_path());
}

Bytes golden_marker() {
  Bytes b = {0x00, 0x01, 0x00, 0x00};  // CDR_LE
  u32(b, 2);                           // header.stamp.sec                  0
  u32(b, 0);                           // header.stamp.nanosec              4
  u32(b, 4);                           // header.frame_id length            8
  text(b, "map");                      //                                  12
  u32(b, 4);                           // ns length                        16
  text(b, "ego");                      //                                  20
  u32(b, 7);                           // id                               24
  u32(b, 3);                           // type CYLINDER                    28
  u32(b, 0);                           // action ADD                       32
  pad(b, 4);                           // align to 8                       36
  f64(b, 1.5);                         // pose.position.x                  40
  f64(b, -2.0);                        // .y                               48
  f64(b, 0.0);                         // .z                               56
  f64(b, 0.0);                         // pose.orientation.x               64
  f64(b, 0.0);                         // .y                               72
  f64(b, 0.0);                         // .z                               80
  f64(b, 1.0);                         // .w                               88
  f64(b, 3.0);                         // scale.x                          96
  f64(b, 3.0);                         // scale.y                         104
  f64(b, 0.125);                       // scale.z                         112
  f32(b, 0.0f);                        // color.r                         120
  f32(b, 0.5f);                        // color.g                         124
  f32(b, 1.0f);                        // color.b                         128
  f32(b, 0.25f);                       // color.a                         132
  u32(b, 0);                           // lifetime.sec                    136
  u32(b, 0);                           // lifetime.nanosec                140
  b.push_back(0);                      // frame_locked                    144
  pad(b, 3);                           // align the length to 4           145
  u32(b, 1);                           // points: sequence length         148
  f64(b, 1.0);                         // points[0].x (152 is 8-aligned)  152
  f64(b, 2.0);                         // .y                              160
  f64(b, 3.0);                         // .z                              168
  u32(b, 0);                           // colors: empty                   176
  u32(b, 1);                           // texture_resource "" length      180
  b.push_back(0);                      //                                 184
  pad(b, 3);                           //                                 185
  u32(b, 0);                           // texture.header.stamp.sec        188
  u32(b, 0);                           // .nanosec                        192
  u32(b, 1);                           // texture.header.frame_id ""      196
  b.push_back(0);                      //                                 200
  pad(b, 3);                           //                                 201
  u32(b, 1);                           // texture.format ""               204
  b.push_back(0);                      //                                 208
  pad(b, 3);                           //                                 209
  u32(b, 0);                           // texture.data: empty             212
  u32(b, 0);                           // uv_coordinates: empty           216
  u32(b, 3);                           // text "hi" length                220
  text(b, "hi");                       //                                 224
  pad(b, 1);                           //                                 227
  u32(b, 1);                           // mesh_resource ""                228
  b.push_back(0);                      //                                 232
  pad(b, 3);                           //                                 233
  u32(b, 1);                           // mesh_file.filename ""           236
  b.push_back(0);                      //                                 240
  pad(b, 3);                           //                                 241
  u32(b, 0);                           // mesh_file.data: empty           244
  b.push_back(1);  // mesh_use_embedded_materials     248 -> 249 bytes of payload
  return b;
}

TEST(Xcdr1Golden, VisualizationMsgsMarker) {
  Wire wire(101);
  OwnedSample<msg::Marker> m;
  m->header = {{2, 0}, dds_string_dup("map")};
  m->ns = dds_string_dup("ego");
  m->id = 7;
  m->type = visualization_msgs_msg_dds__Marker_Constants_CYLINDER;
  m->action = visualization_msgs_msg_dds__Marker_Constants_ADD;
  m->pose = {{1.5, -2.0, 0.0}, {0.0, 0.0, 0.0, 1.0}};
  m->scale = {3.0, 3.0, 0.125};
  m->color = {0.0f, 0.5f, 1.0f, 0.25f};
  m->points._buffer =
      static_cast<geometry_msgs_msg_dds__Point_*>(dds_alloc(sizeof(geometry_msgs_msg_dds__Point_)));
  m->points._length = m->points._maximum = 1;
  m->points._release = true;
  m->points._buffer[0] = {1.0, 2.0, 3.0};
  m->texture_resource = dds_string_dup("");
  m->texture.header.frame_id = dds_string_dup("");
  m->texture.format = dds_string_dup("");
  m->text = dds_string_dup("hi");
  m->mesh_resource = dds_string_dup("");
  m->mesh_file.filename = dds_string_dup("");
  m->mesh_use_embedded_materials = true;
  const Bytes golden = golden_marker();
  OwnedSample<msg::Marker> back;
  const Bytes wire_bytes = wire.round_trip(*m, golden, "rt/dtmpc_test/marker", back.get());
  // Cyclone pads serialized data to a multiple of 4 and says how much in the two low bits of the
  // options (XTypes 1.3, 7.6.3.1.2): 249 payload bytes get 3 padding bytes, options 0x0003. A
  // reader accepts the unpadded form as well (the golden bytes decode below).
  Bytes padded = golden;
  padded[3] = 0x03;
  pad(padded, 3);
  EXPECT_EQ(wire_bytes, padded);
  EXPECT_STREQ(back->ns, "ego");
  EXPECT_EQ(back->id, 7);
  EXPECT_EQ(back->type, 3);
  EXPECT_EQ(back->pose.position.y, -2.0);
  EXPECT_EQ(back->scale.z, 0.125);
  EXPECT_EQ(back->color.a, 0.25f);
  ASSERT_EQ(back->points._length, 1u);
  EXPECT_EQ(back->points._buffer[0].z, 3.0);
  EXPECT_STREQ(back->text, "hi");
  EXPECT_STREQ(back->mesh_file.filename, "");
  EXPECT_TRUE(back->mesh_use_embedded_materials);
}

Bytes golden_object() {
  Bytes b = {0x00, 0x01, 0x00, 0x00};  // CDR_LE
  u32(b, 2);                           // id "a" length                     0
  text(b, "a");                        //                                   4
  pad(b, 2);                           //                                   6
  u32(b, 1);                           // group "" length                   8
  b.push_back(0);                      //                                  12
  b.push_back(1);                      // object_class CLASS_CAR (uint8)   13
  pad(b, 2);                           // align to 8                       14
  f64(b, 1.0);                         // x_m                              16
  f64(b, 2.0);                         // y_m                              24
  f64(b, 0.5);                         // heading_rad                      32
  f64(b, 3.0);                         // speed_mps                        40
  f64(b, 0.25);                        // covariance_m2[0] (float64[4]:    48
  f64(b, 0.0);                         //   no length, no padding)         56
  f64(b, 0.0);                         //                                  64
  f64(b, 0.25);                        //                                  72
  f64(b, 0.5);                         // sigma_speed_mps                  80
  f64(b, 0.75);                        // existence_probability            88
  f64(b, 4.5);                         // length_m                         96
  f64(b, 2.0);                         // width_m                         104
  u32(b, 1);                           // routes: sequence length         112
  u32(b, 2);                           // routes[0].route "r" length      116
  text(b, "r");                        //                                 120
  pad(b, 6);                           // align to 8                      122
  f64(b, 1.0);                         // routes[0].probability           128
  f64(b, 12.0);  // routes[0].s_on_route_m          136 -> 144 bytes of payload
  return b;
}

TEST(Xcdr1Golden, DtmpcMsgsObject) {
  Wire wire(102);
  OwnedSample<msg::Object> o;
  o->id = dds_string_dup("a");
  o->group = dds_string_dup("");
  o->object_class = dtmpc_msgs_msg_dds__Object_Constants_CLASS_CAR;
  o->x_m = 1.0;
  o->y_m = 2.0;
  o->heading_rad = 0.5;
  o->speed_mps = 3.0;
  o->covariance_m2[0] = o->covariance_m2[3] = 0.25;
  o->sigma_speed_mps = 0.5;
  o->existence_probability = 0.75;
  o->length_m = 4.5;
  o->width_m = 2.0;
  o->routes._buffer = static_cast<dtmpc_msgs_msg_dds__RouteHypothesis_*>(
      dds_alloc(sizeof(dtmpc_msgs_msg_dds__RouteHypothesis_)));
  o->routes._length = o->routes._maximum = 1;
  o->routes._release = true;
  o->routes._buffer[0] = {dds_string_dup("r"), 1.0, 12.0};
  OwnedSample<msg::Object> back;
  EXPECT_EQ(wire.round_trip(*o, golden_object(), "rt/dtmpc_test/object", back.get()),
            golden_object());
  EXPECT_STREQ(back->id, "a");
  EXPECT_EQ(back->object_class, 1);
  EXPECT_EQ(back->covariance_m2[3], 0.25);
  EXPECT_EQ(back->width_m, 2.0);
  ASSERT_EQ(back->routes._length, 1u);
  EXPECT_STREQ(back->routes._buffer[0].route, "r");
  EXPECT_EQ(back->routes._buffer[0].s_on_route_m, 12.0);
}

// The size of what a node publishes per replan, for docs/ros2.md: a Plan of M = 2 branches over
// N = 60 steps (phantom_cleared, the paper's horizon) and its MarkerArray. The Plan must hold at
// least its branches' states and inputs as doubles (a lower bound that catches a layout that
// drops them) and stays far below what a replan period carries over loopback (< 1 MiB).
TEST(PlanSize, TwoBranchesOverSixtyStepsOnTheWire) {
  const Scenario s =
      load_scenario("phantom_cleared", {"loop.duration_s=0.4", "solver.time_budget_s=5.0"});
  const RunResult run = run_closed_loop(s);
  ASSERT_FALSE(run.steps.empty());
  const PlannerStep& step = run.steps.back();
  ASSERT_TRUE(step.solved) << step.note;
  const int M = step.plan.num_branches(), N = s.config.ocp.num_steps;
  ASSERT_EQ(M, 2);
  ASSERT_EQ(N, 60);
  const int nx = mpcc_state_dim(run.config.loop.planner_model);
  OwnedSample<msg::Plan> plan;
  const ReplanRecord& record = run.records.back();
  encode(step, record, nx, kDefaultFrameId, plan.get());
  OwnedSample<msg::MarkerArray> markers;
  encode_markers(step, record, run.config, kDefaultFrameId, markers.get());
  Wire wire(104);
  const Bytes plan_bytes = wire.serialized(*plan, "rt/dtmpc_test/plan");
  const Bytes marker_bytes = wire.serialized(*markers, "rt/dtmpc_test/markers");
  const size_t branch_doubles = static_cast<size_t>(M) * ((N + 1) * nx + N * 3);
  EXPECT_GE(plan_bytes.size(), 8 * branch_doubles);
  EXPECT_LT(plan_bytes.size(), 1u << 20);
  std::cout << "serialized Plan (M = " << M << ", N = " << N << ", nx = " << nx
            << "): " << plan_bytes.size() << " bytes; MarkerArray: " << marker_bytes.size()
            << " bytes; run-log record: "
            << plan_record_to_json(step, record, run.config).dump().size() << " bytes of JSON\n";
}

}  // namespace
}  // namespace dtmpc::dds
