#include "ingest/decoder_factory.hpp"

#include <stdexcept>

#include "ingest/hesai_decoder.hpp"
#include "ingest/velodyne_decoder.hpp"

namespace rt {

SpinOptions spin_options(const SourceConfig& c) {
  return SpinOptions{.cut_azimuth_deg = c.cut_azimuth_deg,
                     .min_range_m = c.min_range_m,
                     .max_range_m = c.max_range_m,
                     .fov_min_deg = c.fov_min_deg,
                     .fov_max_deg = c.fov_max_deg,
                     .ros_compatible_azimuth = c.velodyne_ros_azimuth};
}

std::unique_ptr<ScanDecoder> make_decoder(const SourceConfig& c) {
  if (c.metadata.empty()) throw std::runtime_error("source: 'metadata' (the sensor's metadata / calibration file) is required");
  switch (c.family) {
    case SensorFamily::kOuster:
      return std::make_unique<OusterDecoder>(load_ouster_metadata(c.metadata),
                                             OusterDecodeOptions{.second_return = c.ouster_second_return});
    case SensorFamily::kVelodyne:
      return std::make_unique<VelodyneDecoder>(velodyne_model_from(c.velodyne_model), load_velodyne_calibration(c.metadata),
                                               spin_options(c));
    case SensorFamily::kHesai:
      return std::make_unique<HesaiDecoder>(hesai_model_from(c.hesai_model), load_hesai_calibration(c.metadata), spin_options(c));
  }
  throw std::runtime_error("source: unknown sensor family");
}

std::string sensor_of_packet_size(std::size_t bytes) {
  if (bytes == 1206) return "a Velodyne (VLP-16, VLP-32C, HDL-32E: source.family velodyne)";
  std::string hesai;
  for (const HesaiModel m : {HesaiModel::kPandar40P, HesaiModel::kPandar64, HesaiModel::kPandarQT64, HesaiModel::kPandarQT128,
                             HesaiModel::kPandarXT16, HesaiModel::kPandarXT32, HesaiModel::kPandarXT32M}) {
    const std::size_t size = hesai_packet_bytes(m);
    if (bytes == size || (m == HesaiModel::kPandar40P && bytes == size + 4)) {
      hesai += std::string(hesai.empty() ? "" : ", ") + hesai_model_name(m);
    }
  }
  if (!hesai.empty()) return "a Hesai " + hesai + " (source.family hesai)";
  // An Ouster packet holds 16 columns of every beam: several kilobytes.
  if (bytes >= 3000) return "an Ouster (source.family ouster, with the sensor's metadata)";
  return "";
}

}  // namespace rt
