#include "payloads.hpp"

namespace humanav::bench {

dds::Qos latency_qos() { return dds::Qos().reliable(DDS_SECS(10)).volatile_durability().keep_last(1); }

dds::Qos throughput_qos() {
  dds::Qos qos;
  qos.reliable(DDS_SECS(10)).volatile_durability().keep_all();
  dds_qset_resource_limits(qos.get(), 10'000, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return qos;
}

msg::Owned<humanav_msg_Image> Payload<humanav_msg_Image>::make() {
  msg::Owned<humanav_msg_Image> image;
  msg::assign(image->header.frame_id, "CameraTop_optical");
  image->width = 640;
  image->height = 480;
  image->step = 640 * 3;
  msg::assign(image->encoding, "rgb8");
  auto data = msg::resize(image->data, kPayloadBytes);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i * 13);
  return image;
}

msg::Owned<humanav_msg_PointCloud> Payload<humanav_msg_PointCloud>::make() {
  msg::Owned<humanav_msg_PointCloud> cloud;
  msg::assign(cloud->header.frame_id, "rgbd_optical");
  cloud->width = 320;
  cloud->height = 240;
  cloud->is_dense = true;
  auto xyz = msg::resize(cloud->xyz, kPayloadBytes / sizeof(float));  // 76,800 points x 3
  for (size_t i = 0; i < xyz.size(); ++i) xyz[i] = static_cast<float>(i % 1000) * 0.01f;
  return cloud;
}

}  // namespace humanav::bench
