#include "ingest/frame_source_factory.hpp"

#include <filesystem>
#include <stdexcept>

#include "ingest/decoder_factory.hpp"
#include "ingest/decoding_frame_source.hpp"
#include "ingest/pcap_stream.hpp"
#include "ingest/pcd_source.hpp"
#include "ingest/udp_stream.hpp"
#include "sim/simulated_stream.hpp"

namespace rt {
namespace {

DecodingSourceOptions source_options(const SourceConfig& c, std::string description, bool replay) {
  DecodingSourceOptions o;
  o.incomplete = c.incomplete_frames == IncompleteFrames::kDrop ? IncompletePolicy::kDrop : IncompletePolicy::kPublish;
  o.complete_threshold = static_cast<float>(c.min_complete);
  o.replay = replay;
  o.description = std::move(description);
  return o;
}

}  // namespace

std::unique_ptr<DecodingFrameSource> make_udp_frame_source(std::unique_ptr<UdpPacketStream> stream,
                                                           std::unique_ptr<ScanDecoder> decoder, DecodingSourceOptions options,
                                                           bool hold) {
  UdpPacketStream* raw = stream.get();
  options.stream_drops = [raw] { return raw->kernel_drops(); };
  auto src = std::make_unique<DecodingFrameSource>(std::move(stream), std::move(decoder), std::move(options));
  // The source owns the stream, so the callback never outlives it.
  if (hold) raw->set_hold([s = src.get()] { return s->frame_due_steady_ns(); });
  return src;
}

std::unique_ptr<FrameSource> make_frame_source(const SourceConfig& config) {
  switch (config.type) {
    case SourceType::kPcd:
      return std::make_unique<PcdFolderSource>(
          PcdFolderOptions{.folder = config.pcd_folder, .rate_hz = config.pcd_rate_hz, .loop = config.loop});
    case SourceType::kPcap: {
      if (!std::filesystem::exists(config.pcap)) throw std::runtime_error("capture " + config.pcap + ": file not found");
      auto decoder = make_decoder(config);
      // The source filters the port (not the stream), so that packets to
      // other ports are counted: a replay with the wrong port says so.
      auto stream = std::make_unique<PcapPacketStream>(
          PcapReplayOptions{.path = config.pcap, .port = 0, .speed = config.replay_speed, .loop = config.loop});
      DecodingSourceOptions options = source_options(config, "replay " + config.pcap, true);
      options.port = config.port;
      return std::make_unique<DecodingFrameSource>(std::move(stream), std::move(decoder), std::move(options));
    }
    case SourceType::kUdp: {
      auto decoder = make_decoder(config);
      UdpOptions uo;
      uo.bind_address = config.bind_address;
      uo.port = config.port;
      uo.multicast_group = config.multicast_group;
      uo.receive_buffer_bytes = config.receive_buffer_bytes;
      uo.batch = config.receive_batch;
      uo.coalesce_us = config.receive_coalesce_us;
      return make_udp_frame_source(std::make_unique<UdpPacketStream>(uo), std::move(decoder),
                                   source_options(config, "udp " + config.bind_address + ":" + std::to_string(config.port), false),
                                   config.receive_hold);
    }
    case SourceType::kSimulated: {
      SimulatedStream sim = make_simulated_stream(config.scenario, /*realtime=*/config.replay_speed > 0, /*loop=*/true);
      auto decoder = std::make_unique<OusterDecoder>(parse_ouster_metadata(sim.metadata_json, "<simulator metadata>"),
                                                     OusterDecodeOptions{.second_return = config.ouster_second_return});
      return std::make_unique<DecodingFrameSource>(std::move(sim.packets), std::move(decoder),
                                                   source_options(config, "simulator", false));
    }
  }
  throw std::runtime_error("unknown source type");
}

}  // namespace rt
