#include "dds/qos.h"

namespace lmsckf::dds {

namespace fdds = eprosima::fastdds::dds;

StreamQos StreamQos::fromYaml(const ConfigNode& node, StreamQos defaults) {
  StreamQos q = defaults;
  node.read("reliable", q.reliable);
  node.read("transient_local", q.transient_local);
  node.readInRange("depth", q.depth, 1, 400);  // 400 = Fast DDS' max_samples_per_instance default
  node.finish();
  return q;
}

namespace {

template <typename Qos>
void apply(const StreamQos& q, Qos& qos) {
  qos.reliability().kind = q.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = q.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = q.depth;
}

}  // namespace

fdds::DataWriterQos writerQos(const StreamQos& q) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  apply(q, qos);
  // Synchronous publishing: measured lower latency than async + flow control.
  qos.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  // Unbounded sequences (images) need reallocation; never fully PREALLOCATED.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // Data-sharing refuses unbounded types; keep it off rather than "automatic".
  qos.data_sharing().off();
  return qos;
}

fdds::DataReaderQos readerQos(const StreamQos& q) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  apply(q, qos);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  qos.data_sharing().off();
  return qos;
}

}  // namespace lmsckf::dds
