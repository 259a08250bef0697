#pragma once
// PointCloud messages <-> PCL clouds.

#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace humanav::msg {

/// The message's points as a PCL cloud. Organized (width x height, NaN kept) when
/// `keep_organized`, otherwise only the finite points.
pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const humanav_msg_PointCloud& cloud, bool keep_organized = false);

/// Fills a PointCloud message (no colours) from a PCL cloud.
void to_cloud_msg(const pcl::PointCloud<pcl::PointXYZ>& in, humanav_msg_PointCloud& out);

}  // namespace humanav::msg
