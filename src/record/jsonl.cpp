#include "record/jsonl.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace rt {
namespace {

// printf-append into a string: formatted on the stack, then appended (the
// string grows only by what is written).
template <class... Args> void appendf(std::string& out, const char* fmt, Args... args) noexcept {
  char buf[256];
  const int n = std::snprintf(buf, sizeof buf, fmt, args...);
  if (n <= 0) return;
  if (static_cast<std::size_t>(n) < sizeof buf) {
    out.append(buf, static_cast<std::size_t>(n));
    return;
  }
  const std::size_t old = out.size();
  out.resize(old + static_cast<std::size_t>(n) + 1);
  std::snprintf(out.data() + old, static_cast<std::size_t>(n) + 1, fmt, args...);
  out.resize(old + static_cast<std::size_t>(n));
}

// A number with `decimals` digits after the point, as printf's "%.Nf" writes
// it (std::to_chars rounds the exact binary value alike); JSON has no
// NaN/Inf: null.
void append_number(std::string& out, double v, int decimals = 4) noexcept {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[400];  // the largest double in fixed notation with 9 decimals fits
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (r.ec == std::errc{}) out.append(buf, static_cast<std::size_t>(r.ptr - buf));
  else out += "null";
}

void append_escaped(std::string& out, const std::string& s) {
  out += '"';
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      appendf(out, "\\u%04x", static_cast<unsigned>(c));
    } else {
      out += c;
    }
  }
  out += '"';
}

}  // namespace

void append_json_line(const ObjectList& list, const std::string& sensor_id, double latency_ms, std::string& out) {
  out += "{\"sensor_id\":";
  append_escaped(out, sensor_id);
  appendf(out, ",\"frame\":%llu,\"stamp\":%.6f,\"latency_ms\":", static_cast<unsigned long long>(list.frame_seq),
          static_cast<double>(list.sensor_stamp_ns) * 1e-9);
  append_number(out, latency_ms, 3);
  out += ",\"objects\":[";
  for (std::size_t i = 0; i < list.objects.size(); ++i) {
    const TrackedObject& o = list.objects[i];
    if (i) out += ',';
    appendf(out, "{\"id\":%u,\"class\":\"%s\",\"class_probs\":[", o.id, class_name(o.object_class));
    for (int c = 0; c < kNumClasses; ++c) {
      if (c) out += ',';
      append_number(out, o.class_smoothed[static_cast<std::size_t>(c)]);
    }
    out += "],\"existence\":";
    append_number(out, o.existence);
    out += o.confirmed ? ",\"confirmed\":true" : ",\"confirmed\":false";
    const struct {
      const char* key;
      double value;
    } fields[] = {{"x", o.state[0]},        {"y", o.state[1]},        {"z", o.z},
                  {"l", o.dims[0]},         {"w", o.dims[1]},         {"h", o.dims[2]},
                  {"yaw", o.state[4]},      {"vx", o.state[2]},       {"vy", o.state[3]},
                  {"yaw_rate", o.state[5]}, {"l_std", o.dims_std[0]}, {"w_std", o.dims_std[1]},
                  {"h_std", o.dims_std[2]}, {"age", o.age_s},         {"map_x", o.map_x},
                  {"map_y", o.map_y}};
    for (const auto& f : fields) {
      out += ",\"";
      out += f.key;
      out += "\":";
      append_number(out, f.value);
    }
    appendf(out, ",\"points\":%u,\"lat\":", o.num_points);
    append_number(out, o.lat, 9);
    out += ",\"lon\":";
    append_number(out, o.lon, 9);
    out += '}';
  }
  out += "]}\n";
}

namespace {

void append_snapshot(std::string& out, const TrackSnapshot& t) {
  appendf(out, "{\"id\":%u,\"class\":\"%s\"", t.id, class_name(t.object_class));
  const struct {
    const char* key;
    double value;
  } fields[] = {{"x", t.x}, {"y", t.y}, {"vx", t.vx}, {"vy", t.vy}, {"yaw", t.yaw}, {"l", t.length}, {"w", t.width}};
  for (const auto& f : fields) {
    appendf(out, ",\"%s\":", f.key);
    append_number(out, f.value);
  }
  appendf(out, ",\"stamp\":%.6f}", static_cast<double>(t.stamp_ns) * 1e-9);
}

}  // namespace

void append_zone_stats_json(const ZoneStats& s, const std::string& sensor_id, const char* frame, std::string& out) {
  out += "{\"zone_stats\":{\"sensor_id\":";
  append_escaped(out, sensor_id);
  out += ",\"zone\":";
  append_escaped(out, s.name);
  appendf(out, ",\"kind\":\"%s\",\"frame\":\"%s\",\"interval_s\":", stats_kind_name(s.kind), frame);
  append_number(out, s.interval_s, 0);
  appendf(out, ",\"start\":%.6f,\"end\":%.6f,\"frames\":%u,\"occupied_frames\":%u,\"occupancy\":",
          static_cast<double>(s.start_ns) * 1e-9, static_cast<double>(s.end_ns) * 1e-9, s.frames, s.occupied_frames);
  append_number(out, s.occupancy);
  out += ",\"queue_mean_m\":";
  append_number(out, s.queue_mean_m, 2);
  out += ",\"queue_max_m\":";
  append_number(out, s.queue_max_m, 2);
  out += ",\"queue_mean_vehicles\":";
  append_number(out, s.queue_mean_vehicles, 2);
  appendf(out, ",\"queue_max_vehicles\":%u,\"headways\":%u,\"headway_mean_s\":", s.queue_max_vehicles, s.headways);
  append_number(out, s.headway_mean_s, 3);
  out += ",\"headway_min_s\":";
  append_number(out, s.headway_min_s, 3);
  out += ",\"gap_mean_s\":";
  append_number(out, s.gap_mean_s, 3);
  out += ",\"gap_min_s\":";
  append_number(out, s.gap_min_s, 3);
  out += ",\"classes\":{";
  for (std::size_t c = 0; c < static_cast<std::size_t>(kNumClasses); ++c) {
    appendf(out, "%s\"%s\":{\"count\":%u,\"count_against\":%u,\"speed_samples\":%u,\"mean_speed\":", c ? "," : "",
            class_name(static_cast<ObjectClass>(c)), s.count[c], s.count_against[c], s.speed_samples[c]);
    append_number(out, s.mean_speed[c], 3);
    out += ",\"p85_speed\":";
    append_number(out, s.p85_speed[c], 3);
    out += '}';
  }
  out += "}}}\n";
}

void append_event_json(const TrafficEvent& e, std::uint64_t seq, const std::string& sensor_id, const char* frame, std::string& out) {
  out += "{\"event\":{\"sensor_id\":";
  append_escaped(out, sensor_id);
  appendf(out, ",\"seq\":%llu,\"kind\":\"%s\",\"stamp\":%.6f,\"zone\":", static_cast<unsigned long long>(seq), event_name(e.kind),
          static_cast<double>(e.stamp_ns) * 1e-9);
  append_escaped(out, e.zone_name);
  appendf(out, ",\"frame\":\"%s\",\"x\":", frame);
  append_number(out, e.x);
  out += ",\"y\":";
  append_number(out, e.y);
  out += ",\"value\":";
  append_number(out, e.value);
  out += ",\"first\":";
  append_snapshot(out, e.a);
  out += ",\"second\":";
  if (e.has_b) append_snapshot(out, e.b);
  else out += "null";
  out += "}}\n";
}

std::string traffic_recording_path(const std::string& objects_path) {
  const std::string ext = ".jsonl";
  if (objects_path.size() > ext.size() && objects_path.compare(objects_path.size() - ext.size(), ext.size(), ext) == 0)
    return objects_path.substr(0, objects_path.size() - ext.size()) + ".traffic.jsonl";
  return objects_path + ".traffic.jsonl";
}

JsonlRecorder::JsonlRecorder(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "a");
  if (file_ == nullptr) throw std::runtime_error(path + ": cannot open for recording: " + std::strerror(errno));
  line_.reserve(1 << 16);
}

JsonlRecorder::~JsonlRecorder() {
  if (file_ != nullptr) std::fclose(file_);
}

bool JsonlRecorder::write(const ObjectList& list, const std::string& sensor_id, double latency_ms) noexcept {
  if (file_ == nullptr) return false;
  line_.clear();
  append_json_line(list, sensor_id, latency_ms, line_);
  return write_text(line_);
}

bool JsonlRecorder::write_text(const std::string& text) noexcept {
  if (file_ == nullptr) return false;
  // Flush per line: a crash loses nothing, and a full disk shows at once.
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0) {
    error_ = path_ + ": recording stopped: " + std::strerror(errno);
    std::fclose(file_);
    file_ = nullptr;
    return false;
  }
  ++lines_;
  return true;
}

}  // namespace rt
