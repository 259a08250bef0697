#pragma once
// The two payloads of `./humanav bench dds` and the topics and QoS they travel with.
// Both carry 921,600 bytes of data: a 640x480 rgb8 Image and a 320x240 PointCloud (3 floats a point).

#include <humanav/dds/qos.hpp>
#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>

#include <cstddef>
#include <string>
#include <string_view>

namespace humanav::bench {

constexpr size_t kPayloadBytes = 921'600;

/// Ping/pong: reliable keep-last-1, as ddsperf's ping and pong endpoints. One sample is in
/// flight at a time, so the depth does not matter; max blocking as ddsperf's topics (10 s).
dds::Qos latency_qos();
/// Throughput: reliable keep-all with ddsperf's resource limit of 10,000 samples, so the writer
/// blocks when the readers fall behind (flow control) instead of dropping samples.
dds::Qos throughput_qos();

template <class T>
struct Payload;

template <>
struct Payload<humanav_msg_Image> {
  static constexpr std::string_view name = "image";
  static msg::Owned<humanav_msg_Image> make();
  static size_t data_bytes(const humanav_msg_Image& m) { return m.data._length; }
};

template <>
struct Payload<humanav_msg_PointCloud> {
  static constexpr std::string_view name = "point_cloud";
  static msg::Owned<humanav_msg_PointCloud> make();
  static size_t data_bytes(const humanav_msg_PointCloud& m) { return m.xyz._length * sizeof(float) + m.rgb._length; }
};

/// bench/<what>/<payload>, e.g. bench/ping/image: private to the benchmark, not in topics.yaml.
template <class T>
msg::TopicSpec<T> bench_topic(std::string_view what) {
  static const std::string ping = "bench/ping/" + std::string(Payload<T>::name);
  static const std::string pong = "bench/pong/" + std::string(Payload<T>::name);
  static const std::string data = "bench/data/" + std::string(Payload<T>::name);
  const std::string& name = what == "ping" ? ping : what == "pong" ? pong : data;
  return {name, msg::QosProfile::command};
}

}  // namespace humanav::bench
