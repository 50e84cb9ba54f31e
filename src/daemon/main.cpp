// roadside-tracker: the daemon. Reads one YAML file, runs the pipeline,
// publishes over DDS and tells systemd how it is doing.
#include <signal.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>

#include "app/cli.hpp"
#include "app/signals.hpp"
#include "calibrate/level_source.hpp"
#include "config/config_loader.hpp"
#include "daemon/logging.hpp"
#include "daemon/output_sink.hpp"
#include "daemon/systemd_notifier.hpp"
#include "ingest/frame_source_factory.hpp"
#include "ingest/sensor_view.hpp"
#include "pipeline/pipeline.hpp"

namespace {

constexpr int kExitConfig = 2;
constexpr int kExitStart = 1;

std::string status_line(const rt::Pipeline::Status& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.1f fps, latency %.1f ms, %u tracks, sensor %s, %llu deadline misses", s.fps, s.latency_ms,
                s.tracks, rt::sensor_state_name(s.sensor_state), static_cast<unsigned long long>(s.deadline_misses));
  std::string line = buf;
  if (s.mounting_drift_events > 0) {
    std::snprintf(buf, sizeof buf, ", mounting drifted (%llu times; ground %.2f deg, %+.3f m off)",
                  static_cast<unsigned long long>(s.mounting_drift_events), s.mounting_tilt_deg, s.mounting_height_offset_m);
    line += buf;
  }
  return line;
}

const char* kThreadNames[] = {"ingest", "preprocess", "track"};

// mounting.auto: height, roll and pitch from the ground of the first
// auto_seconds of frames (as roadside-calibrate fits them; the configured roll
// picks upright or upside down, yaw is kept). Nothing when no ground is found.
std::optional<rt::MountingConfig> auto_level(const rt::DaemonConfig& config) {
  rt::SourceConfig src = config.source;
  src.replay_speed = 0.0;  // a replay or the simulator: as fast as possible
  src.pcd_rate_hz = 0.0;
  src.loop = false;
  rt::calibrate::GroundFitOptions o;
  o.roll_hint_deg = config.mounting.roll_deg;
  o.yaw_deg = config.mounting.yaw_deg;
  auto source = rt::make_frame_source(src);
  const double s = config.mounting.auto_seconds;
  const auto r = rt::calibrate::level_source(*source, o, {.sensor_seconds = s, .wall_seconds = 2 * s + 5});
  if (!r.ok) {
    spdlog::error("mounting.auto: not levelled ({}); using the configured mounting", r.reason);
    return std::nullopt;
  }
  for (const auto& w : r.warnings) spdlog::warn("mounting.auto: {}", w);
  const auto& m = config.mounting;
  spdlog::info(
      "mounting.auto: height {:.3f} m, roll {:.3f} deg, pitch {:.3f} deg from {} of {} frames (configured {:.3f} m, "
      "{:.3f}, {:.3f}); ground rms {:.3f} m, per-frame spread roll {:.3f} pitch {:.3f} deg; yaw kept at {:.3f} deg",
      r.mounting.height, r.mounting.roll_deg, r.mounting.pitch_deg, r.frames_fitted, r.frames, m.height, m.roll_deg, m.pitch_deg,
      r.ground_rms_m, r.roll_sd_deg, r.pitch_sd_deg, m.yaw_deg);
  rt::MountingConfig out = m;
  out.height = r.mounting.height;
  out.roll_deg = r.mounting.roll_deg;
  out.pitch_deg = r.mounting.pitch_deg;
  return out;
}

// The levelled values replace the file's on every (re)load.
void apply_levelled(rt::DaemonConfig& c, const std::optional<rt::MountingConfig>& levelled) {
  if (!levelled) return;
  c.mounting.height = levelled->height;
  c.mounting.roll_deg = levelled->roll_deg;
  c.mounting.pitch_deg = levelled->pitch_deg;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"roadside-tracker: tracks traffic participants with one roadside lidar and publishes them over DDS"};
  rt::app::ConfigArgs args;
  bool check_only = false, print_config = false, reference = false, version = false;
  rt::app::add_config_option(app, args, "YAML configuration file (default: the embedded simulated demo)");
  rt::app::add_set_option(app, args);
  app.add_flag("--check-config", check_only, "validate the configuration and exit");
  app.add_flag("--print-config", print_config, "print the effective configuration (every key) and exit");
  app.add_flag("--config-reference", reference, "print the configuration reference (Markdown) and exit");
  rt::app::add_version_flag(app, version);
  CLI11_PARSE(app, argc, argv);

  if (version) {
    std::cout << "roadside-tracker " << rt::app::version() << "\n";
    return 0;
  }
  if (reference) {
    std::cout << rt::config_reference_markdown();
    return 0;
  }

  const std::string config_name = args.path.empty() ? rt::kEmbeddedConfigName : args.path;
  auto loaded = rt::app::load_config_or_report("roadside-tracker", args);
  if (!loaded) return kExitConfig;
  rt::DaemonConfig config = std::move(*loaded);
  // The view (vertical field of view, beam spacing, horizontal window): from
  // the sensor's metadata where the configuration leaves it open.
  rt::SensorView sensor_view;
  try {
    sensor_view = rt::sensor_view(config.source);
  } catch (const std::exception& e) {
    std::cerr << "roadside-tracker: the view from the sensor's metadata is unknown: " << e.what() << "\n";
  }
  const rt::ResolvedView view = rt::apply_sensor_view(sensor_view, config.given, config.preprocess);
  if (print_config) {
    std::cout << rt::dump_config(config, view.notes());
    return 0;
  }
  if (check_only) {
    std::cout << config_name << ": configuration is valid (hash " << rt::config_hash(config) << ")\n";
    return 0;
  }

  rt::setup_logging(config.log.level);
  if (!rt::set_log_level(config.log.level)) spdlog::warn("log.level '{}' is unknown; using info", config.log.level);
  spdlog::info("view: {}", view.summary());
  for (const auto& w : view.warnings) spdlog::warn("view: {}", w);

  // Every thread inherits this mask; the main thread takes the signals synchronously.
  const rt::app::SignalSet signals({SIGTERM, SIGINT, SIGHUP, SIGUSR1});
  signal(SIGPIPE, SIG_IGN);

  rt::SystemdNotifier systemd;
  std::unique_ptr<rt::Pipeline> pipeline;
  std::unique_ptr<rt::DaemonOutput> output;
  std::optional<rt::MountingConfig> levelled;
  try {
    if (config.mounting.auto_level) {
      levelled = auto_level(config);
      apply_levelled(config, levelled);
    }
    auto source = rt::make_frame_source(config.source);
    output = std::make_unique<rt::DaemonOutput>(config);
    pipeline = std::make_unique<rt::Pipeline>(config, std::move(source), *output, rt::app::version(), rt::config_hash(config));
  } catch (const std::exception& e) {
    spdlog::critical("cannot start: {}", e.what());
    return kExitStart;
  }
  pipeline->start();
  spdlog::info("roadside-tracker {} started: node {}, source {}, config {} (hash {}), DDS domain {}", rt::app::version(),
               config.node.id, pipeline->source_description(), config_name, rt::config_hash(config), config.dds.domain_id);
  systemd.ready("starting: " + pipeline->source_description());

  // Watchdog: ping at half the interval, and only while every thread's
  // heartbeat has advanced since the last ping, so a stalled stage gets the
  // service restarted.
  using Clock = std::chrono::steady_clock;
  const auto ping_period = std::chrono::microseconds(systemd.watchdog_usec() / 2);
  auto next_ping = Clock::now();
  auto next_status = Clock::now() + std::chrono::seconds(1);
  auto last_stall_log = Clock::time_point{};
  auto last_beats = pipeline->heartbeats();
  bool stalled_track = false;
  bool stopping = false;
  // A source that assembles no frame in its first seconds says why, once.
  const auto no_frame_check = Clock::now() + std::chrono::seconds(5);
  bool no_frame_said = false;

  while (!pipeline->finished()) {
    const int sig = signals.wait(std::chrono::milliseconds(100));
    if (rt::app::is_stop_signal(sig)) {
      spdlog::info("{} received: draining and stopping", sig == SIGTERM ? "SIGTERM" : "SIGINT");
      systemd.stopping();
      stopping = true;
      pipeline->request_stop();
      break;
    }
    if (sig == SIGHUP) {
      systemd.reloading();
      try {
        auto next = rt::load_config(args.path, args.overrides);
        apply_levelled(next, levelled);
        rt::apply_sensor_view(sensor_view, next.given, next.preprocess);
        const auto restart_keys = rt::restart_only_changes(config, next);
        for (const auto& k : restart_keys) spdlog::warn("reload: {} changed but needs a restart; keeping the running value", k);
        config = rt::merge_live_changes(config, next);
        pipeline->apply_config(config, rt::config_hash(config));
        output->set_log_period(config.log.rate_limit_s);
        rt::set_log_level(config.log.level);
        spdlog::info("reloaded {} (hash {}); tracks kept", config_name, rt::config_hash(config));
      } catch (const std::exception& e) {
        spdlog::error("reload refused, keeping the running configuration: {}", e.what());
      }
      systemd.status(status_line(pipeline->status()));
      systemd.ready(status_line(pipeline->status()));
    }
    if (sig == SIGUSR1 && config.pipeline.fault_switches) {
      stalled_track = !stalled_track;
      spdlog::warn("fault switch: tracking stage {}", stalled_track ? "stalled" : "resumed");
      pipeline->set_stalled(rt::Thread::kTrack, stalled_track);
    }

    const auto now = Clock::now();
    if (systemd.watchdog_enabled() && now >= next_ping) {
      const auto beats = pipeline->heartbeats();
      std::string stuck;
      for (std::size_t i = 0; i < beats.size(); ++i)
        if (beats[i] == last_beats[i]) stuck += std::string(stuck.empty() ? "" : ", ") + kThreadNames[i];
      if (stuck.empty()) {
        systemd.watchdog();
        last_beats = beats;
      } else if (now - last_stall_log > std::chrono::seconds(5)) {
        spdlog::error("thread(s) {} stalled: not feeding the watchdog", stuck);
        last_stall_log = now;
      }
      next_ping = now + ping_period;
    }
    if (!no_frame_said && now >= no_frame_check) {
      no_frame_said = true;
      if (pipeline->frames_assembled() == 0) spdlog::warn("no frame assembled in 5 s: {}", pipeline->no_frame_reason());
    }
    if (now >= next_status) {
      systemd.status(status_line(pipeline->status()));
      next_status = now + std::chrono::seconds(1);
    }
  }
  if (!stopping) {
    spdlog::info("source ended: draining and stopping");
    systemd.stopping();
  }
  pipeline->join();
  const auto s = pipeline->status();
  if (const std::string damage = pipeline->source_damage(); !damage.empty()) {
    spdlog::warn("stopped after {} frames ({} deadline misses); the capture is damaged at {}", s.frames_processed,
                 s.deadline_misses, damage);
  } else {
    spdlog::info("stopped after {} frames ({} deadline misses)", s.frames_processed, s.deadline_misses);
  }
  if (!stopping && pipeline->frames_assembled() == 0) {
    // A replay that decodes nothing is a failure, and says why.
    spdlog::error("the source ended without a frame: {}", pipeline->no_frame_reason());
    return 1;
  }
  return 0;
}
