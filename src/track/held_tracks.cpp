#include "track/held_tracks.hpp"

#include "core/atomic_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace rt {

namespace {

constexpr const char* kHeader = "roadside-tracker held tracks 1";

bool same_mounting(const MountingConfig& m, double h, double r, double p, double y) noexcept {
  constexpr double kTol = 1e-6;
  return std::abs(m.height - h) <= kTol && std::abs(m.roll_deg - r) <= kTol && std::abs(m.pitch_deg - p) <= kTol &&
         std::abs(m.yaw_deg - y) <= kTol;
}

}  // namespace

std::string held_tracks_path(const std::string& dir) { return dir + "/held_tracks.txt"; }

bool save_held_tracks(const std::string& dir, const MountingConfig& mounting, const std::vector<Tracker::HeldTrack>& held,
                      std::string& error) {
  const std::string path = held_tracks_path(dir);
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) {
    error = tmp + ": " + std::strerror(errno);
    return false;
  }
  bool ok = std::fprintf(f, "%s\nmounting %.9g %.9g %.9g %.9g\n", kHeader, mounting.height, mounting.roll_deg, mounting.pitch_deg,
                         mounting.yaw_deg) > 0;
  for (const Tracker::HeldTrack& h : held) {
    ok = ok && std::fprintf(f, "%.4f %.4f %.6f %.3f %.3f %.3f", h.x, h.y, h.yaw, h.l, h.w, h.h) > 0;
    for (double p : h.cls) ok = ok && std::fprintf(f, " %.6f", p) > 0;
    ok = ok && std::fputc('\n', f) != EOF;
  }
  return finish_atomic_write(f, ok, tmp, path, error);
}

bool load_held_tracks(const std::string& dir, const MountingConfig& mounting, std::vector<Tracker::HeldTrack>& held,
                      std::string& message) {
  held.clear();
  message.clear();
  const std::string path = held_tracks_path(dir);
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) {
    if (errno != ENOENT) message = path + ": " + std::strerror(errno);
    return false;
  }
  char line[512];
  double mh = 0, mr = 0, mp = 0, my = 0;
  bool ok = std::fgets(line, sizeof(line), f) != nullptr && std::strncmp(line, kHeader, std::strlen(kHeader)) == 0 &&
            std::fscanf(f, " mounting %lf %lf %lf %lf", &mh, &mr, &mp, &my) == 4;
  if (!ok) {
    message = path + ": not a held-tracks file of this version: discarded";
  } else if (!same_mounting(mounting, mh, mr, mp, my)) {
    message = path + ": the mounting changed: discarded";
    ok = false;
  }
  while (ok) {
    Tracker::HeldTrack h;
    if (std::fscanf(f, " %lf %lf %lf %lf %lf %lf", &h.x, &h.y, &h.yaw, &h.l, &h.w, &h.h) != 6) break;
    for (double& p : h.cls) ok = ok && std::fscanf(f, " %lf", &p) == 1;
    if (!ok || !std::isfinite(h.x) || !std::isfinite(h.y) || !(h.l > 0.0) || !(h.w > 0.0) || !(h.h > 0.0)) {
      message = path + ": malformed line: discarded";
      ok = false;
      break;
    }
    held.push_back(h);
  }
  std::fclose(f);
  if (!ok) held.clear();
  return ok;
}

}  // namespace rt
