// The PCD reader against PCL's: files written by pcl::PCDWriter in every
// variant (ascii, binary, binary_compressed), with a field layout as real data
// sets ship it (Ouster: x y z intensity t reflectivity ring ambient range) and
// with fields in another order and of other types, read by pcl::PCDReader and
// by read_pcd: the same points, value for value.
#define PCL_NO_PRECOMPILE
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include "ingest/pcd_io.hpp"
#include "ouster_pcl_point.hpp"
#include "test_support.hpp"

// Another order and other types: double coordinates after the rest, an
// 8-bit channel, a signed field, a double time stamp that is not read as t.
struct EIGEN_ALIGN16 ShuffledPoint {
  std::uint8_t channel;
  std::int16_t noise;
  double z;
  float intensity;
  double x;
  std::int32_t tag;
  double y;
  std::uint32_t time;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
POINT_CLOUD_REGISTER_POINT_STRUCT(ShuffledPoint, (std::uint8_t, channel,
                                                  channel)(std::int16_t, noise, noise)(double, z, z)(float, intensity, intensity)(
                                                     double, x, x)(std::int32_t, tag, tag)(double, y, y)(std::uint32_t, time, time))

namespace {

enum class Variant { kAscii, kBinary, kCompressed };
const char* name(Variant v) { return v == Variant::kAscii ? "ascii" : v == Variant::kBinary ? "binary" : "binary_compressed"; }

template <class P> void write_variant(const std::string& path, const pcl::PointCloud<P>& cloud, Variant v) {
  pcl::PCDWriter w;
  int rc = 0;
  if (v == Variant::kAscii) rc = w.writeASCII(path, cloud);
  else if (v == Variant::kBinary) rc = w.writeBinary(path, cloud);
  else rc = w.writeBinaryCompressed(path, cloud);
  REQUIRE(rc == 0);
}

std::filesystem::path temp_dir(const char* what) {
  const auto d = std::filesystem::temp_directory_path() / (std::string("rt_pcd_pcl_") + what + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// Points, some with NaN coordinates (PCL keeps them, read_pcd skips them).
pcl::PointCloud<OusterPoint> ouster_cloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-120.0F, 120.0F), inten(0.0F, 3000.0F);
  std::uniform_int_distribution<std::uint32_t> t(0, 99999999), range(0, 200000);
  std::uniform_int_distribution<int> u16(0, 65535), ring(0, 127);
  pcl::PointCloud<OusterPoint> c;
  for (std::size_t i = 0; i < n; ++i) {
    OusterPoint p;
    p.x = coord(rng);
    p.y = coord(rng);
    p.z = coord(rng) / 10.0F;
    p.data[3] = 1.0F;
    if (i % 97 == 5) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    p.intensity = inten(rng);
    p.t = t(rng);
    p.reflectivity = static_cast<std::uint16_t>(u16(rng));
    p.ring = static_cast<std::uint16_t>(ring(rng));
    p.ambient = static_cast<std::uint16_t>(u16(rng));
    p.range = range(rng);
    c.push_back(p);
  }
  c.width = static_cast<std::uint32_t>(n);
  c.height = 1;
  c.is_dense = false;
  return c;
}

// Every point PCL read with finite coordinates, in order, equals ours.
template <class P, class Ring, class T>
void check_equal(const pcl::PointCloud<P>& theirs, const rt::PointCloud& ours, Ring ring_of, T t_of) {
  std::size_t k = 0, mismatched = 0;
  for (const P& p : theirs.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    REQUIRE(k < ours.size());
    const bool same = ours.x[k] == static_cast<float>(p.x) && ours.y[k] == static_cast<float>(p.y) &&
                      ours.z[k] == static_cast<float>(p.z) && ours.intensity[k] == p.intensity && ours.ring[k] == ring_of(p) &&
                      ours.t_offset_ns[k] == t_of(p);
    if (!same) ++mismatched;
    ++k;
  }
  CHECK(k == ours.size());
  CHECK(mismatched == 0);
}

}  // namespace

TEST_CASE("pcd: every variant pcl::PCDWriter writes reads as pcl::PCDReader reads it (Ouster layout)", "[ingest][pcd]") {
  const auto dir = temp_dir("ouster");
  const auto cloud = ouster_cloud(5000, 1);
  std::size_t finite = 0;
  for (const auto& p : cloud.points) finite += std::isfinite(p.x) ? 1 : 0;
  for (const Variant v : {Variant::kAscii, Variant::kBinary, Variant::kCompressed}) {
    INFO(name(v));
    const std::string path = (dir / (std::string(name(v)) + ".pcd")).string();
    write_variant(path, cloud, v);
    pcl::PointCloud<OusterPoint> theirs;
    pcl::PCDReader reader;
    REQUIRE(reader.read(path, theirs) == 0);
    REQUIRE(theirs.size() == cloud.size());
    rt::PointCloud ours;
    rt::read_pcd(path, ours);
    CHECK(ours.size() == finite);
    check_equal(
        theirs, ours, [](const OusterPoint& p) { return p.ring; }, [](const OusterPoint& p) { return p.t; });
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("pcd: fields in another order and of other types, in every variant, read as PCL reads them", "[ingest][pcd]") {
  const auto dir = temp_dir("shuffled");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-80.0, 80.0);
  std::uniform_int_distribution<int> ch(0, 255), noise(-30000, 30000);
  pcl::PointCloud<ShuffledPoint> cloud;
  for (int i = 0; i < 3000; ++i) {
    ShuffledPoint p;
    p.channel = static_cast<std::uint8_t>(ch(rng));
    p.noise = static_cast<std::int16_t>(noise(rng));
    p.x = coord(rng);
    p.y = coord(rng);
    p.z = coord(rng) / 8.0;
    p.intensity = static_cast<float>(ch(rng)) * 0.5F;
    p.tag = -i;
    p.time = static_cast<std::uint32_t>(i) * 1000U;
    cloud.push_back(p);
  }
  for (const Variant v : {Variant::kAscii, Variant::kBinary, Variant::kCompressed}) {
    INFO(name(v));
    const std::string path = (dir / (std::string(name(v)) + ".pcd")).string();
    write_variant(path, cloud, v);
    pcl::PointCloud<ShuffledPoint> theirs;
    REQUIRE(pcl::PCDReader().read(path, theirs) == 0);
    rt::PointCloud ours;
    rt::read_pcd(path, ours);
    REQUIRE(ours.size() == cloud.size());
    check_equal(
        theirs, ours, [](const ShuffledPoint& p) { return static_cast<std::uint16_t>(p.channel); },
        [](const ShuffledPoint& p) { return p.time; });
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("pcd: damaged binary_compressed files are refused with the file and the problem", "[ingest][pcd]") {
  const auto dir = temp_dir("damaged");
  const std::string path = (dir / "c.pcd").string();
  write_variant(path, ouster_cloud(2000, 3), Variant::kCompressed);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  rt::PointCloud out;
  REQUIRE_NOTHROW(rt::parse_pcd(bytes, "c.pcd", out));
  const std::size_t data = bytes.find("DATA binary_compressed\n") + 23;
  CHECK_THROWS_WITH(rt::parse_pcd(bytes.substr(0, data + 100), "c.pcd", out),
                    Catch::Contains("c.pcd") && Catch::Contains("shorter than its compressed size"));
  std::string corrupt = bytes;
  for (std::size_t i = data + 8; i < data + 40; ++i) corrupt[i] = static_cast<char>(0xE0);  // back references before the start
  CHECK_THROWS_WITH(rt::parse_pcd(corrupt, "c.pcd", out), Catch::Contains("corrupt"));
  std::string wrong_size = bytes;
  wrong_size[data + 4] = static_cast<char>(wrong_size[data + 4] + 1);
  CHECK_THROWS_WITH(rt::parse_pcd(wrong_size, "c.pcd", out), Catch::Contains("expected POINTS x point size"));
  std::filesystem::remove_all(dir);
}

namespace {
// Field `name` of point i of a PCL blob, as PCL stores it, or NaN if absent.
double blob_value(const pcl::PCLPointCloud2& b, std::size_t i, const std::string& name) {
  for (const auto& f : b.fields) {
    if (f.name != name) continue;
    const std::uint8_t* p = b.data.data() + i * b.point_step + f.offset;
    auto get = [p](auto v) {
      std::memcpy(&v, p, sizeof v);
      return static_cast<double>(v);
    };
    switch (f.datatype) {
      case pcl::PCLPointField::INT8: return get(std::int8_t{});
      case pcl::PCLPointField::UINT8: return get(std::uint8_t{});
      case pcl::PCLPointField::INT16: return get(std::int16_t{});
      case pcl::PCLPointField::UINT16: return get(std::uint16_t{});
      case pcl::PCLPointField::INT32: return get(std::int32_t{});
      case pcl::PCLPointField::UINT32: return get(std::uint32_t{});
      case pcl::PCLPointField::FLOAT32: return get(float{});
      case pcl::PCLPointField::FLOAT64: return get(double{});
      default: break;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

TEST_CASE("pcd: a real data set's PCD reads as PCL reads it", "[ingest][pcd][data]") {
  const auto file = rt::test::shared_data() / "nebula/velodyne_vlp16/1673400472138016708.pcd";
  RT_REQUIRE_DATA(file);
  pcl::PCLPointCloud2 blob;
  REQUIRE(pcl::PCDReader().read(file.string(), blob) == 0);
  rt::PointCloud ours;
  rt::read_pcd(file.string(), ours);
  REQUIRE(ours.size() == 14831);
  // nebula's fields: intensity uint8, channel (the ring) uint16, time_stamp uint32.
  std::size_t k = 0, mismatched = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(blob.width) * blob.height; ++i) {
    const double x = blob_value(blob, i, "x"), y = blob_value(blob, i, "y"), z = blob_value(blob, i, "z");
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;
    REQUIRE(k < ours.size());
    if (!(ours.x[k] == static_cast<float>(x) && ours.y[k] == static_cast<float>(y) && ours.z[k] == static_cast<float>(z) &&
          ours.intensity[k] == static_cast<float>(blob_value(blob, i, "intensity")) &&
          ours.ring[k] == static_cast<std::uint16_t>(blob_value(blob, i, "channel")) &&
          ours.t_offset_ns[k] == static_cast<std::uint32_t>(blob_value(blob, i, "time_stamp"))))
      ++mismatched;
    ++k;
  }
  CHECK(k == ours.size());
  CHECK(mismatched == 0);
}
