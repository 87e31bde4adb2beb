#include "dtmpc/dds/qos.h"

namespace dtmpc::dds {
namespace {

QosPtr make_qos(dds_reliability_kind_t reliability, dds_durability_kind_t durability,
                int32_t depth) {
  QosPtr qos(dds_create_qos());
  dds_qset_reliability(qos.get(), reliability, DDS_MSECS(100));
  dds_qset_durability(qos.get(), durability);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, depth);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos.get(), 1, &xcdr1);
  return qos;
}

}  // namespace

QosPtr ros_qos(Durability durability, int32_t depth) {
  const bool latched = durability == Durability::kTransientLocal;
  return make_qos(DDS_RELIABILITY_RELIABLE,
                  latched ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE,
                  depth > 0 ? depth : (latched ? 1 : 10));
}

QosPtr sensor_qos() { return make_qos(DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE, 10); }

}  // namespace dtmpc::dds
