// roadside-echo: what a traffic centre sees of a node. Subscribes to the
// object lists and diagnostics and prints them as a live table, or as JSON
// lines (--json) in the same schema as the daemon's recording.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "app/cli.hpp"
#include "app/signals.hpp"
#include "dds/dds_subscriber.hpp"
#include "record/jsonl.hpp"

namespace {

const char* state_name(roadside_SensorState s) {
  switch (s) {
    case roadside_SENSOR_OK: return "ok";
    case roadside_SENSOR_NO_DATA: return "no_data";
    case roadside_SENSOR_STALE: return "stale";
    case roadside_SENSOR_DEGRADED: return "degraded";
  }
  return "unknown";
}

std::string diagnostics_json(const roadside_Diagnostics& d) {
  char buf[4096];
  std::string refusals;
  for (std::uint32_t i = 0; i < d.refusals._length; ++i) {
    char r[96];
    std::snprintf(r, sizeof r, "%s\"%s\":%llu", i ? "," : "", d.refusals._buffer[i].reason,
                  static_cast<unsigned long long>(d.refusals._buffer[i].count));
    refusals += r;
  }
  std::string stages;
  for (std::uint32_t i = 0; i < d.stages._length; ++i) {
    const auto& s = d.stages._buffer[i];
    char r[160];
    std::snprintf(r, sizeof r, "%s\"%s\":{\"last_ms\":%.3f,\"mean_ms\":%.3f,\"p99_ms\":%.3f}", i ? "," : "", s.stage,
                  s.latency.last_ms, s.latency.mean_ms, s.latency.p99_ms);
    stages += r;
  }
  std::string cases;
  for (std::uint32_t i = 0; i < d.measurement_cases._length; ++i) {
    const auto& c = d.measurement_cases._buffer[i];
    char r[80];
    std::snprintf(r, sizeof r, "%s\"%s\":%llu", i ? "," : "", c.name, static_cast<unsigned long long>(c.count));
    cases += r;
  }
  std::snprintf(
      buf, sizeof buf,
      "{\"diagnostics\":{\"sensor_id\":\"%s\",\"stamp\":%.6f,\"sensor_state\":\"%s\",\"sensor_detail\":\"%s\","
      "\"packets_received\":%llu,\"packets_dropped\":%llu,\"packets_refused\":%llu,\"refusals\":{%s},"
      "\"frames_assembled\":%llu,\"frames_incomplete\":%llu,\"frames_processed\":%llu,\"frames_shed\":%llu,"
      "\"deadline_misses\":%llu,\"deadline_ms\":%.1f,\"stages\":{%s},"
      "\"end_to_end\":{\"last_ms\":%.3f,\"mean_ms\":%.3f,\"p99_ms\":%.3f},"
      "\"points\":{\"input\":%u,\"after_range\":%u,\"after_ground\":%u,\"after_static\":%u,\"after_background\":%u,\"after_"
      "voxel\":%u},"
      "\"clusters\":%u,\"tracks\":%u,\"tracks_confirmed\":%u,\"tracks_tentative\":%u,\"cpu_percent\":%.2f,\"rss_bytes\":%llu,"
      "\"uptime_s\":%.1f,"
      "\"version\":\"%s\",\"config_hash\":\"%s\",\"recording_error\":\"%s\",\"reader_refusals\":%llu,\"measurement_cases\":{%s},"
      "\"background\":{\"state\":\"%s\",\"age_s\":%.1f,\"share\":%.4f},"
      "\"lanes\":{\"state\":\"%s\",\"learned_cells\":%u,\"votes\":%llu}}}",
      d.sensor_id, static_cast<double>(d.stamp_ns) * 1e-9, state_name(d.sensor_state), d.sensor_detail,
      static_cast<unsigned long long>(d.packets_received), static_cast<unsigned long long>(d.packets_dropped),
      static_cast<unsigned long long>(d.packets_refused), refusals.c_str(), static_cast<unsigned long long>(d.frames_assembled),
      static_cast<unsigned long long>(d.frames_incomplete), static_cast<unsigned long long>(d.frames_processed),
      static_cast<unsigned long long>(d.frames_shed), static_cast<unsigned long long>(d.deadline_misses), d.deadline_ms,
      stages.c_str(), d.end_to_end.last_ms, d.end_to_end.mean_ms, d.end_to_end.p99_ms, d.points_input, d.points_after_range,
      d.points_after_ground, d.points_after_static, d.points_after_background, d.points_after_voxel, d.clusters, d.tracks,
      d.tracks_confirmed, d.tracks_tentative, d.cpu_percent, static_cast<unsigned long long>(d.rss_bytes), d.uptime_s, d.version,
      d.config_hash, d.recording_error, static_cast<unsigned long long>(d.reader_refusals), cases.c_str(), d.background_state,
      d.background_age_s, d.background_share, d.lanes_state, d.lanes_learned_cells, static_cast<unsigned long long>(d.lanes_votes));
  return buf;
}

void print_table(const roadside_ObjectList& m, const std::string& diag_line, bool clear) {
  if (clear) std::printf("\033[H\033[2J");
  std::printf("node %s  frame %llu  stamp %.3f  latency %.1f ms  %u objects\n", m.sensor_id,
              static_cast<unsigned long long>(m.frame_seq), static_cast<double>(m.sensor_stamp_ns) * 1e-9, m.latency_ms,
              m.objects._length);
  if (!diag_line.empty()) std::printf("%s\n", diag_line.c_str());
  std::printf("%6s %-10s %5s %8s %8s %6s %6s %6s %6s %6s %7s %5s %6s\n", "id", "class", "p", "x", "y", "speed", "yaw", "l", "w",
              "h", "exist", "pts", "age");
  static const char* kClass[] = {"pedestrian", "cyclist", "motorcycle", "car", "truck", "other"};
  for (std::uint32_t i = 0; i < m.objects._length; ++i) {
    const auto& o = m.objects._buffer[i];
    const auto c = static_cast<unsigned>(o.object_class);
    std::printf("%6u %-10s %5.2f %8.2f %8.2f %6.2f %6.1f %6.2f %6.2f %6.2f %7.2f %5u %6.1f\n", o.track_id, c < 6 ? kClass[c] : "?",
                c < 6 ? o.class_probs[c] : 0.0, o.state[0], o.state[1], std::hypot(o.state[2], o.state[3]),
                o.state[4] * 180.0 / M_PI, o.length, o.width, o.height, o.existence, o.num_points, o.age);
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"roadside-echo: prints what a roadside-tracker node publishes over DDS"};
  bool json = false, diagnostics = false, best_effort = false, no_clear = false, points = false, traffic = false;
  double list_topics_s = 0.0;
  rt::app::ConfigArgs args;
  int domain = -1;
  long long count = 0;
  double timeout_s = 0.0;
  app.add_flag("--json", json, "JSON lines (the recording's schema) instead of a table");
  app.add_flag("--diagnostics", diagnostics, "with --json: also print diagnostics lines ({\"diagnostics\": ...})");
  rt::app::add_config_option(app, args, "take domain, topic names and security from this daemon config");
  rt::app::add_domain_option(app, domain);
  app.add_option("-n,--count", count, "exit after this many object lists");
  app.add_option("--timeout", timeout_s, "exit after this many seconds");
  app.add_flag("--best-effort", best_effort, "request best-effort object lists (lossy links)");
  app.add_flag("--no-clear", no_clear, "table mode: do not clear the screen between frames");
  app.add_flag("--traffic", traffic,
               "also subscribe to the traffic statistics and events (docs/traffic.md); one line each ({\"zone_stats\": ...}, "
               "{\"event\": ...})");
  app.add_flag("--points", points, "also subscribe to the debug point clouds; print one line per cloud");
  app.add_option("--list-topics", list_topics_s, "list the topics of every writer discovered within this many seconds, then exit");
  CLI11_PARSE(app, argc, argv);

  // Without --config, the DDS defaults (not the embedded demo's configuration).
  auto loaded = args.path.empty() ? std::optional<rt::DaemonConfig>(rt::DaemonConfig{})
                                  : rt::app::load_config_or_report("roadside-echo", args);
  if (!loaded) return 2;
  rt::DaemonConfig config = std::move(*loaded);
  rt::app::apply_domain(config, domain);
  const rt::app::SignalSet signals({SIGINT, SIGTERM});
  bool stop = false;

  try {
    if (list_topics_s > 0) {
      const auto wait = std::chrono::milliseconds(static_cast<long long>(list_topics_s * 1000));
      for (const auto& t : rt::discover_publications(config.dds, wait)) std::printf("%s\n", t.c_str());
      return 0;
    }
    rt::DdsSubscriber sub(config.dds, best_effort, points);
    std::string traffic_line;
    if (traffic) {
      // Lines in the traffic recording's schema, table mode or not: they are rare.
      sub.enable_traffic(
          config.dds,
          [&](const roadside_ZoneStats& m) {
            rt::ZoneStats s;
            rt::zone_stats_from_dds(m, s);
            traffic_line.clear();
            rt::append_zone_stats_json(s, m.sensor_id, m.frame, traffic_line);
            std::fwrite(traffic_line.data(), 1, traffic_line.size(), stdout);
            std::fflush(stdout);
          },
          [&](const roadside_TrafficEvent& m) {
            rt::TrafficEvent e;
            rt::event_from_dds(m, e);
            traffic_line.clear();
            rt::append_event_json(e, m.event_seq, m.sensor_id, m.frame, traffic_line);
            std::fwrite(traffic_line.data(), 1, traffic_line.size(), stdout);
            std::fflush(stdout);
          });
    }
    const bool clear = !no_clear && isatty(fileno(stdout));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    long long received = 0;
    std::string diag_line, line;
    rt::ObjectList list;
    while (!stop && (count <= 0 || received < count) && (timeout_s <= 0 || std::chrono::steady_clock::now() < deadline)) {
      sub.poll(
          std::chrono::milliseconds(100),
          [&](const roadside_ObjectList& m) {
            ++received;
            if (json) {
              rt::object_list_from_dds(m, list);
              line.clear();
              rt::append_json_line(list, m.sensor_id, m.latency_ms, line);
              std::fwrite(line.data(), 1, line.size(), stdout);
              std::fflush(stdout);
            } else {
              print_table(m, diag_line, clear);
            }
          },
          [&](const roadside_Diagnostics& d) {
            if (json) {
              if (diagnostics) std::printf("%s\n", diagnostics_json(d).c_str());
              std::fflush(stdout);
            } else {
              char buf[256];
              std::snprintf(buf, sizeof buf,
                            "sensor %s  %llu frames  %llu shed  %llu deadline misses  e2e p99 %.1f ms  cpu %.1f %%  rss %.1f MB",
                            state_name(d.sensor_state), static_cast<unsigned long long>(d.frames_processed),
                            static_cast<unsigned long long>(d.frames_shed), static_cast<unsigned long long>(d.deadline_misses),
                            d.end_to_end.p99_ms, d.cpu_percent, static_cast<double>(d.rss_bytes) / 1e6);
              diag_line = buf;
            }
          },
          [&](const roadside_PointCloudDebug& p) {
            std::printf("{\"debug_points\":{\"sensor_id\":\"%s\",\"frame\":%llu,\"count\":%u}}\n", p.sensor_id,
                        static_cast<unsigned long long>(p.frame_seq), p.xyz._length / 3);
            std::fflush(stdout);
          });
      for (const auto& refusal : sub.new_refusals()) std::cerr << "roadside-echo: " << refusal << std::endl;
      stop = rt::app::is_stop_signal(signals.wait(std::chrono::milliseconds(0)));
    }
  } catch (const std::exception& e) {
    std::cerr << "roadside-echo: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
