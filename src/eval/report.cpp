// The evaluator's edges: JSON-lines readers and the JSON / table reports.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "eval/metrics.hpp"

namespace rt::eval {
namespace {
using nlohmann::json;

double num(const json& o, const char* k, double def = 0.0) {
  const auto it = o.find(k);
  if (it == o.end() || it->is_null()) return def;
  if (!it->is_number()) throw std::runtime_error(std::string("field '") + k + "' is not a number");
  return it->get<double>();
}

template <class F> void each_line(const std::string& path, F&& fn) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      fn(json::parse(line));
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": " + e.what());
    }
  }
}

// The fields truth and tracks share: id, class, box centre, size, yaw, velocity.
template <class Obj> void read_box(const json& a, Obj& o) {
  o.id = static_cast<std::int64_t>(num(a, "id"));
  o.cls = class_from_name(a.value("class", std::string("other")));
  o.x = num(a, "x");
  o.y = num(a, "y");
  o.z = num(a, "z");
  o.l = num(a, "l");
  o.w = num(a, "w");
  o.h = num(a, "h");
  o.yaw = num(a, "yaw");
  o.vx = num(a, "vx");
  o.vy = num(a, "vy");
}

json nan_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

ObjectClass class_from_name(const std::string& s) noexcept {
  for (int c = 0; c < kNumClasses; ++c)
    if (s == class_name(static_cast<ObjectClass>(c))) return static_cast<ObjectClass>(c);
  return ObjectClass::kOther;
}

std::vector<TruthFrame> read_truth_jsonl(const std::string& path) {
  std::vector<TruthFrame> out;
  each_line(path, [&](const json& j) {
    TruthFrame f;
    f.frame = static_cast<std::int64_t>(num(j, "frame"));
    f.stamp = num(j, "stamp");
    for (const auto& a : j.at("actors")) {
      TruthObject o;
      read_box(a, o);
      o.hits = static_cast<int>(num(a, "hits", 1e9));
      f.objects.push_back(o);
    }
    out.push_back(std::move(f));
  });
  return out;
}

std::vector<TrackFrame> read_tracks_jsonl(const std::string& path) {
  std::vector<TrackFrame> out;
  each_line(path, [&](const json& j) {
    TrackFrame f;
    f.frame = static_cast<std::int64_t>(num(j, "frame"));
    f.stamp = num(j, "stamp");
    f.latency_ms = num(j, "latency_ms", kNaN);
    for (const auto& a : j.at("objects")) {
      TrackObject o;
      read_box(a, o);
      if (const auto it = a.find("class_probs"); it != a.end() && it->is_array()) {
        for (std::size_t c = 0; c < it->size() && c < o.class_probs.size(); ++c) o.class_probs[c] = (*it)[c].get<double>();
      }
      o.existence = num(a, "existence");
      if (const auto it = a.find("confirmed"); it != a.end() && it->is_boolean()) o.confirmed = it->get<bool>() ? 1 : 0;
      o.yaw_rate = num(a, "yaw_rate");
      f.objects.push_back(o);
    }
    out.push_back(std::move(f));
  });
  return out;
}

std::string result_json(const EvalResult& r) {
  json j;
  j["frames"] = r.frames;
  j["frames_without_tracks"] = r.frames_without_tracks;
  j["period_s"] = r.period_s;
  const auto& c = r.clear;
  j["clear_mot"] = {{"mota", nan_null(c.mota)},
                    {"motp_m", nan_null(c.motp)},
                    {"gt", c.gt},
                    {"tp", c.tp},
                    {"fp", c.fp},
                    {"fn", c.fn},
                    {"id_switches", c.idsw},
                    {"fragmentations", c.frag},
                    {"gt_objects", c.gt_ids},
                    {"tracks", c.track_ids},
                    {"mostly_tracked", c.mostly_tracked},
                    {"partially_tracked", c.partially_tracked},
                    {"mostly_lost", c.mostly_lost}};
  const auto& cc = r.clear_confirmed;
  j["clear_mot_confirmed"] = {{"mota", nan_null(cc.mota)}, {"gt", cc.gt},           {"tp", cc.tp}, {"fp", cc.fp}, {"fn", cc.fn},
                              {"id_switches", cc.idsw},    {"tracks", cc.track_ids}};
  j["confirmation"] = {{"objects", r.confirm.objects},
                       {"confirmed", r.confirm.confirmed},
                       {"frames", r.confirm.frames},
                       {"median_frames", nan_null(r.confirm.median)},
                       {"p90_frames", nan_null(r.confirm.p90)}};
  j["box_overlap"] = {{"min_range_m", r.overlap.min_range_m}, {"max_range_m", r.overlap.max_range_m},
                      {"min_iou", r.overlap.min_iou},         {"vehicles", r.overlap.vehicles},
                      {"frames", r.overlap.frames},           {"good", r.overlap.good},
                      {"share", nan_null(r.overlap.share)},   {"iou_median", nan_null(r.overlap.iou_median)}};
  const auto& h = r.hota;
  j["hota"] = {{"hota", nan_null(h.hota)}, {"deta", nan_null(h.deta)}, {"assa", nan_null(h.assa)},
               {"loca", nan_null(h.loca)}, {"alpha", h.alpha},         {"hota_alpha", h.hota_a}};
  const auto& d = r.dev;
  auto stats = [](const std::vector<double>& v) {
    return json{{"n", v.size()},
                {"median", nan_null(percentile(v, 0.5))},
                {"q25", nan_null(percentile(v, 0.25))},
                {"q75", nan_null(percentile(v, 0.75))}};
  };
  j["errors"] = {{"pose_rmse_m", nan_null(d.pose_rmse)},
                 {"dimension_rmse_m", nan_null(d.dimension_rmse)},
                 {"length_rmse_m", nan_null(d.length_rmse)},
                 {"width_rmse_m", nan_null(d.width_rmse)},
                 {"height_rmse_m", nan_null(d.height_rmse)},
                 {"orientation_rmse_deg", nan_null(d.orientation_rmse_deg)},
                 {"orientation_vehicle_rmse_deg", nan_null(d.orientation_vehicle_rmse_deg)},
                 {"orientation_vru_moving_rmse_deg", nan_null(d.orientation_vru_rmse_deg)},
                 {"orientation_vehicle_deg", stats(d.orientation_vehicle_deg)},
                 {"orientation_vru_moving_deg", stats(d.orientation_vru_deg)},
                 {"orientation_vehicle_moved_rmse_deg", nan_null(d.orientation_vehicle_moved_rmse_deg)},
                 {"orientation_vehicle_moved_deg", stats(d.orientation_vehicle_moved_deg)},
                 {"orientation_vehicle_unmoved_axis_rmse_deg", nan_null(d.orientation_vehicle_unmoved_axis_rmse_deg)},
                 {"orientation_vehicle_unmoved_axis_deg", stats(d.orientation_vehicle_unmoved_axis_deg)},
                 {"vehicle_unmoved_reversed_share", nan_null(d.vehicle_unmoved_reversed_share)},
                 {"velocity_rmse_mps", nan_null(d.velocity_rmse)},
                 {"forward_m", stats(d.forward)},
                 {"lateral_m", stats(d.lateral)},
                 {"orientation_deg", stats(d.orientation_deg)},
                 {"length_m", stats(d.dl)},
                 {"width_m", stats(d.dw)},
                 {"height_m", stats(d.dh)}};
  json conf = json::object();
  for (int t = 0; t < kNumClasses; ++t) {
    json row = json::object();
    for (int p = 0; p < kNumClasses; ++p)
      row[class_name(static_cast<ObjectClass>(p))] = r.cls.confusion[static_cast<std::size_t>(t)][static_cast<std::size_t>(p)];
    conf[class_name(static_cast<ObjectClass>(t))] = row;
  }
  j["classification"] = {{"tracks", r.cls.tracks},
                         {"correct", r.cls.correct},
                         {"track_accuracy", nan_null(r.cls.accuracy)},
                         {"frame_accuracy", nan_null(r.cls.frame_accuracy)},
                         {"confusion_true_by_predicted", conf}};
  j["existence"] = {{"true_tracks", r.ex.true_tracks},
                    {"false_tracks", r.ex.false_tracks},
                    {"false_confirmed", r.ex.false_confirmed},
                    {"mean_true", nan_null(r.ex.mean_true)},
                    {"mean_false", nan_null(r.ex.mean_false)}};
  j["latency_ms"] = {{"frames", r.lat.frames},
                     {"mean", nan_null(r.lat.mean)},
                     {"p50", nan_null(r.lat.p50)},
                     {"p90", nan_null(r.lat.p90)},
                     {"p95", nan_null(r.lat.p95)},
                     {"p99", nan_null(r.lat.p99)},
                     {"max", nan_null(r.lat.max)},
                     {"under_50ms", nan_null(r.lat.under_50)},
                     {"under_100ms", nan_null(r.lat.under_100)}};
  j["objects"] = {{"missed", r.ids.missed_objects}, {"missed_ids", r.ids.missed_ids}, {"broken", r.ids.broken}};
  return j.dump(2);
}

std::string result_table(const EvalResult& r) {
  std::ostringstream s;
  char b[256];
  auto line = [&](const char* name, const char* fmt, double v) {
    std::snprintf(b, sizeof b, fmt, v);
    s << "  " << name;
    for (std::size_t i = std::string(name).size(); i < 28; ++i) s << ' ';
    s << b << "\n";
  };
  const auto& c = r.clear;
  s << "frames " << r.frames << " (without tracks: " << r.frames_without_tracks << "), period " << r.period_s << " s\n";
  s << "CLEAR-MOT\n";
  line("MOTA", "%.4f", c.mota);
  line("MOTP [m]", "%.3f", c.motp);
  line("GT (object-frames)", "%.0f", static_cast<double>(c.gt));
  line("TP", "%.0f", static_cast<double>(c.tp));
  line("FP", "%.0f", static_cast<double>(c.fp));
  line("FN", "%.0f", static_cast<double>(c.fn));
  line("ID switches", "%.0f", static_cast<double>(c.idsw));
  line("fragmentations", "%.0f", static_cast<double>(c.frag));
  line("GT objects", "%.0f", static_cast<double>(c.gt_ids));
  line("track ids", "%.0f", static_cast<double>(c.track_ids));
  line("mostly tracked", "%.0f", c.mostly_tracked);
  line("partially tracked", "%.0f", c.partially_tracked);
  line("mostly lost", "%.0f", c.mostly_lost);
  s << "CLEAR-MOT over the confirmed tracks\n";
  line("MOTA", "%.4f", r.clear_confirmed.mota);
  line("FP", "%.0f", static_cast<double>(r.clear_confirmed.fp));
  line("FN", "%.0f", static_cast<double>(r.clear_confirmed.fn));
  s << "Confirmation (frames from the first with enough returns, both counted)\n";
  line("objects", "%.0f", r.confirm.objects);
  line("confirmed", "%.0f", r.confirm.confirmed);
  line("median frames", "%.1f", r.confirm.median);
  line("p90 frames", "%.1f", r.confirm.p90);
  {
    char head[128];
    std::snprintf(head, sizeof head, "Vehicle boxes from their first confirmed frame, %g-%g m from the sensor's foot\n",
                  r.overlap.min_range_m, r.overlap.max_range_m);
    s << head;
  }
  line("vehicles", "%.0f", r.overlap.vehicles);
  line("frames", "%.0f", r.overlap.frames);
  line("share with a good BEV IoU", "%.3f", r.overlap.share);
  line("median IoU", "%.3f", r.overlap.iou_median);
  s << "HOTA (similarity max(0, 1 - d / 2 m), mean over alpha 0.05..0.95)\n";
  line("HOTA", "%.4f", r.hota.hota);
  line("DetA", "%.4f", r.hota.deta);
  line("AssA", "%.4f", r.hota.assa);
  line("LocA", "%.4f", r.hota.loca);
  s << "Errors (matched pairs)\n";
  line("pose RMSE [m]", "%.3f", r.dev.pose_rmse);
  line("dimension RMSE [m]", "%.3f", r.dev.dimension_rmse);
  line("  length RMSE [m]", "%.3f", r.dev.length_rmse);
  line("  width RMSE [m]", "%.3f", r.dev.width_rmse);
  line("  height RMSE [m]", "%.3f", r.dev.height_rmse);
  line("orientation RMSE [deg]", "%.2f", r.dev.orientation_rmse_deg);
  line("  vehicles [deg]", "%.2f", r.dev.orientation_vehicle_rmse_deg);
  line("    that move [deg]", "%.2f", r.dev.orientation_vehicle_moved_rmse_deg);
  line("    never moving, axis [deg]", "%.2f", r.dev.orientation_vehicle_unmoved_axis_rmse_deg);
  line("    never moving, facing the wrong way", "%.3f", r.dev.vehicle_unmoved_reversed_share);
  line("  on foot, bike > 0.5 m/s", "%.2f", r.dev.orientation_vru_rmse_deg);
  line("velocity RMSE [m/s]", "%.3f", r.dev.velocity_rmse);
  line("forward median [m]", "%.3f", percentile(r.dev.forward, 0.5));
  line("lateral median [m]", "%.3f", percentile(r.dev.lateral, 0.5));
  s << "Classes\n";
  line("track majority accuracy", "%.4f", r.cls.accuracy);
  line("frame accuracy", "%.4f", r.cls.frame_accuracy);
  s << "  confusion (rows true, columns predicted: ped cyc mot car tru oth)\n";
  for (int t = 0; t < kNumClasses; ++t) {
    std::snprintf(b, sizeof b, "    %-11s", class_name(static_cast<ObjectClass>(t)));
    s << b;
    for (int p = 0; p < kNumClasses; ++p) {
      std::snprintf(b, sizeof b, "%5d", r.cls.confusion[static_cast<std::size_t>(t)][static_cast<std::size_t>(p)]);
      s << b;
    }
    s << "\n";
  }
  s << "Existence\n";
  line("true tracks", "%.0f", r.ex.true_tracks);
  line("false tracks", "%.0f", r.ex.false_tracks);
  line("  confirmed", "%.0f", r.ex.false_confirmed);
  line("mean existence, true", "%.3f", r.ex.mean_true);
  line("mean existence, false", "%.3f", r.ex.mean_false);
  s << "Objects\n";
  line("missed objects", "%.0f", r.ids.missed_objects);
  line("broken (several ids)", "%.0f", r.ids.broken);
  if (r.lat.frames > 0) {
    s << "Latency [ms]\n";
    line("mean", "%.2f", r.lat.mean);
    line("p50", "%.2f", r.lat.p50);
    line("p95", "%.2f", r.lat.p95);
    line("p99", "%.2f", r.lat.p99);
    line("max", "%.2f", r.lat.max);
    line("share < 50 ms", "%.4f", r.lat.under_50);
    line("share < 100 ms", "%.4f", r.lat.under_100);
  }
  return s.str();
}

}  // namespace rt::eval
