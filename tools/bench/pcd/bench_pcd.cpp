// PCD reading figures: points per second of read_pcd for each PCD variant
// (ascii, binary, binary_compressed) of a real data set's cloud, written by
// pcl::PCDWriter with the field layout Ouster data sets ship (x y z intensity
// t reflectivity ring ambient range, mixed types), beside PCL's own reader;
// and a PCD folder of those frames played at 10 Hz (how late each frame is).
//
//   bench-pcd [PCD_FILE] [--reads N] [--points N]
//
// PCD_FILE: the cloud whose points are used (default: the VLS-128 frame of
// ../shared/data/nebula); --points N: its first N points only. Figures are
// medians over N reads (default 20).
#define PCL_NO_PRECOMPILE
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "ingest/pcd_io.hpp"
#include "ingest/pcd_source.hpp"
#include "ingest/ouster_pcl_point.hpp"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <class F> double median_seconds(int n, F&& f) {
  std::vector<double> s;
  for (int i = 0; i < n; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return median(s);
}

}  // namespace

int main(int argc, char** argv) {
  std::string input = std::string(RT_SOURCE_DIR) + "/../shared/data/nebula/velodyne_vls128/1585897255376374245.pcd";
  int reads = 20;
  std::size_t max_points = 0;  // 0 = every point of the file
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reads" && i + 1 < argc) reads = std::max(1, std::atoi(argv[++i]));
    else if (a == "--points" && i + 1 < argc) max_points = static_cast<std::size_t>(std::max(0, std::atoi(argv[++i])));
    else if (a == "-h" || a == "--help") {
      std::printf("usage: bench-pcd [PCD_FILE] [--reads N] [--points N]\n");
      return 0;
    } else input = a;
  }
  rt::PointCloud src;
  try {
    rt::read_pcd(input, src);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench-pcd: %s\n", e.what());
    return 1;
  }
  pcl::PointCloud<OusterPoint> cloud;
  const std::size_t n_points = max_points > 0 ? std::min(max_points, src.size()) : src.size();
  for (std::size_t i = 0; i < n_points; ++i) {
    OusterPoint p;
    p.x = src.x[i];
    p.y = src.y[i];
    p.z = src.z[i];
    p.data[3] = 1.0F;
    p.intensity = src.intensity[i];
    p.t = src.t_offset_ns[i];
    p.reflectivity = static_cast<std::uint16_t>(src.intensity[i]);
    p.ring = src.ring[i];
    p.ambient = static_cast<std::uint16_t>(i & 0xFFFF);
    const float r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    p.range = static_cast<std::uint32_t>(r * 1000.0F);
    cloud.push_back(p);
  }
  const auto dir = std::filesystem::temp_directory_path() / ("bench_pcd_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::printf(
      "bench-pcd: %zu points of %s, layout x y z intensity t reflectivity ring ambient range "
      "(F4 F4 F4 F4 U4 U2 U2 U2 U4), written by pcl::PCDWriter; median of %d reads\n",
      cloud.size(), std::filesystem::path(input).filename().c_str(), reads);
  std::printf("%-18s %10s %10s %14s %10s %14s %8s\n", "variant", "file MB", "ours ms", "ours points/s", "PCL ms", "PCL points/s",
              "ratio");
  const char* names[3] = {"ascii", "binary", "binary_compressed"};
  std::string ascii_path;
  for (int v = 0; v < 3; ++v) {
    const std::string path = (dir / (std::string(names[v]) + ".pcd")).string();
    pcl::PCDWriter w;
    const int rc = v == 0   ? w.writeASCII(path, cloud)
                   : v == 1 ? w.writeBinary(path, cloud)
                            : w.writeBinaryCompressed(path, cloud);
    if (rc != 0) {
      std::fprintf(stderr, "bench-pcd: PCL could not write %s\n", path.c_str());
      return 1;
    }
    if (v == 0) ascii_path = path;
    rt::PointCloud ours;
    const double t_ours = median_seconds(reads, [&] { rt::read_pcd(path, ours); });
    pcl::PointCloud<OusterPoint> theirs;
    const double t_pcl = median_seconds(std::max(1, reads / 4), [&] { pcl::PCDReader().read(path, theirs); });
    const double n = static_cast<double>(cloud.size());
    std::printf("%-18s %10.2f %10.3f %14.3e %10.3f %14.3e %8.1f\n", names[v],
                static_cast<double>(std::filesystem::file_size(path)) / 1e6, t_ours * 1e3, n / t_ours, t_pcl * 1e3, n / t_pcl,
                t_pcl / t_ours);
  }
  // A folder of 30 ascii frames (the slowest variant) played at 10 Hz.
  const auto folder = dir / "folder";
  std::filesystem::create_directories(folder);
  for (int i = 0; i < 30; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%04d.pcd", i);
    std::filesystem::copy_file(ascii_path, folder / name);
  }
  rt::PcdFolderSource source(rt::PcdFolderOptions{.folder = folder.string(), .rate_hz = 10.0, .loop = false});
  rt::Frame frame;
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> late_ms;
  int frames = 0;
  for (rt::SourceStatus st; (st = source.next(frame, std::chrono::milliseconds(100))) != rt::SourceStatus::kEnd;) {
    if (st != rt::SourceStatus::kFrame) continue;
    const double due = frames * 100.0;
    const double at = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    late_ms.push_back(at - due);
    ++frames;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "folder of %d ascii frames at 10 Hz: %.2f s (%.2f s due), each frame ready %.1f ms (median) / %.1f ms (max) "
      "after its slot began, of a 100 ms period\n",
      frames, wall, (frames - 1) * 0.1, median(late_ms), *std::max_element(late_ms.begin(), late_ms.end()));
  std::filesystem::remove_all(dir);
  return 0;
}
