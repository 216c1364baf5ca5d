// Publishing side of the DDS round-trip test (spawned by test_dds):
//   lmsckf_test_dds_peer DOMAIN PREFIX DATASET_DIR IMU_COUNT
// Waits (condition variables, bounded) until the test's readers matched,
// publishes one stereo pair and IMU_COUNT IMU samples reliably, waits until
// they are acknowledged, exits 0. Any failure exits non-zero with a message.
#include <chrono>
#include <iostream>
#include <string>

#include "dds/conversions.h"
#include "dds/endpoint.h"
#include "dds/participant.h"
#include "dds/topics.h"
#include "roundtrip_data.h"

int main(int argc, char** argv) {
  namespace dds = lmsckf::dds;
  namespace test = lmsckf::test;
  using lmsckf::ImuSample;
  using namespace std::chrono_literals;
  if (argc != 5) {
    std::cerr << "usage: lmsckf_test_dds_peer DOMAIN PREFIX DATASET_DIR IMU_COUNT\n";
    return 2;
  }
  try {
    dds::ParticipantConfig pc;
    pc.domain_id = std::stoi(argv[1]);
    pc.transport = dds::TransportMode::kShmOnly;
    pc.name = "roundtrip_peer";
    const std::string prefix = argv[2];
    const test::RoundTripData data = test::loadRoundTripData(argv[3], std::stoul(argv[4]));

    dds::Participant participant(pc);
    const auto qos_img = dds::StreamQos::sensor(true, 2);
    const auto qos_imu = dds::StreamQos::sensor(true, 400);
    dds::Writer<sensor_msgs::msg::Image> cam0(participant, dds::rosTopic(prefix + "/cam0/image_raw"), qos_img);
    dds::Writer<sensor_msgs::msg::Image> cam1(participant, dds::rosTopic(prefix + "/cam1/image_raw"), qos_img);
    dds::Writer<sensor_msgs::msg::Imu> imu(participant, dds::rosTopic(prefix + "/imu0"), qos_imu);
    if (!cam0.waitForMatched(1, 20s) || !cam1.waitForMatched(1, 20s) || !imu.waitForMatched(1, 20s)) {
      std::cerr << "peer: readers did not match within 20 s\n";
      return 3;
    }
    bool ok = cam0.write(dds::toImageMsg(data.stereo.cam0, data.stereo.t_ns, "cam0"));
    ok = cam1.write(dds::toImageMsg(data.stereo.cam1, data.stereo.t_ns, "cam1")) && ok;
    for (const ImuSample& s : data.imu) ok = imu.write(dds::toImuMsg(s, "imu0")) && ok;
    if (!ok) {
      std::cerr << "peer: a write failed\n";
      return 4;
    }
    if (!cam0.waitForAcknowledgments(20s) || !cam1.waitForAcknowledgments(20s) || !imu.waitForAcknowledgments(20s)) {
      std::cerr << "peer: samples not acknowledged within 20 s\n";
      return 5;
    }
    std::cout << "peer: published " << (data.real ? "real EuRoC" : "generated") << " stereo pair + " << data.imu.size()
              << " IMU samples on domain " << pc.domain_id << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "peer: " << e.what() << "\n";
    return 1;
  }
}
