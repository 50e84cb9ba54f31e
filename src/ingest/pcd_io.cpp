#include "ingest/pcd_io.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace rt {
namespace {

[[noreturn]] void fail(const std::string& origin, const std::string& what) {
  throw std::runtime_error("PCD " + origin + ": " + what);
}

struct Field {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::size_t count = 1;
  std::size_t offset = 0;  // byte offset in a binary point
};

double read_value(const std::uint8_t* p, const Field& f) {
  switch (f.type) {
    case 'F':
      if (f.size == 4) { float v; std::memcpy(&v, p, 4); return v; }
      if (f.size == 8) { double v; std::memcpy(&v, p, 8); return v; }
      break;
    case 'U':
      if (f.size == 1) return p[0];
      if (f.size == 2) { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
      if (f.size == 4) { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
      if (f.size == 8) { std::uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
      break;
    case 'I':
      if (f.size == 1) return static_cast<std::int8_t>(p[0]);
      if (f.size == 2) { std::int16_t v; std::memcpy(&v, p, 2); return v; }
      if (f.size == 4) { std::int32_t v; std::memcpy(&v, p, 4); return v; }
      if (f.size == 8) { std::int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
      break;
    default: break;
  }
  return 0.0;
}

int field_index(const std::vector<Field>& fs, std::initializer_list<const char*> names) {
  for (const char* n : names)
    for (std::size_t i = 0; i < fs.size(); ++i)
      if (fs[i].name == n) return static_cast<int>(i);
  return -1;
}

}  // namespace

void parse_pcd(const std::string& bytes, const std::string& origin, PointCloud& out) {
  out.clear();
  std::vector<Field> fields;
  std::size_t points = 0;
  bool have_points = false;
  std::string data_kind;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    const std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) fail(origin, "header ends without a DATA line");
    std::string line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "FIELDS") {
      std::string n;
      while (ls >> n) fields.push_back(Field{n});
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      for (auto& f : fields) {
        std::string v;
        if (!(ls >> v)) fail(origin, key + " has fewer entries than FIELDS");
        if (key == "TYPE") {
          f.type = v.empty() ? '?' : v[0];
        } else {
          const long n = std::strtol(v.c_str(), nullptr, 10);
          if (n < 1 || n > 1 << 16) fail(origin, key + " entry '" + v + "' invalid");
          (key == "SIZE" ? f.size : f.count) = static_cast<std::size_t>(n);
        }
      }
    } else if (key == "POINTS") {
      long long n = -1;
      ls >> n;
      if (n < 0) fail(origin, "POINTS is not a count");
      points = static_cast<std::size_t>(n);
      have_points = true;
    } else if (key == "WIDTH" && !have_points) {
      long long n = 0;
      ls >> n;
      points = n > 0 ? static_cast<std::size_t>(n) : 0;
    } else if (key == "DATA") {
      ls >> data_kind;
      break;
    }
  }
  if (data_kind.empty()) fail(origin, "no DATA line");
  if (fields.empty()) fail(origin, "no FIELDS line");
  std::size_t stride = 0;
  for (auto& f : fields) {
    f.offset = stride;
    stride += f.size * f.count;
  }
  const int ix = field_index(fields, {"x"}), iy = field_index(fields, {"y"}), iz = field_index(fields, {"z"});
  if (ix < 0 || iy < 0 || iz < 0) fail(origin, "fields x, y, z are required");
  const int ii = field_index(fields, {"intensity", "reflectivity", "i"});
  const int ir = field_index(fields, {"ring", "channel", "laser_id"});
  const int it = field_index(fields, {"t", "time", "timestamp", "time_stamp"});
  if (points > (1U << 26)) fail(origin, "POINTS too large");
  out.reserve(points);

  auto push = [&](const double* v) {
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) return;
    out.push_back(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]),
                  static_cast<float>(v[3]), static_cast<std::uint16_t>(v[4]), static_cast<std::uint32_t>(v[5]));
  };
  const int idx[6] = {ix, iy, iz, ii, ir, it};
  if (data_kind == "binary") {
    if (bytes.size() - pos < points * stride) fail(origin, "binary data shorter than POINTS x point size");
    const auto* base = reinterpret_cast<const std::uint8_t*>(bytes.data() + pos);
    for (std::size_t k = 0; k < points; ++k) {
      const std::uint8_t* p = base + k * stride;
      double v[6] = {0, 0, 0, 0, 0, 0};
      for (int j = 0; j < 6; ++j)
        if (idx[j] >= 0) v[j] = read_value(p + fields[static_cast<std::size_t>(idx[j])].offset, fields[static_cast<std::size_t>(idx[j])]);
      push(v);
    }
  } else if (data_kind == "ascii") {
    // Column of each field's first value in an ascii line.
    std::vector<std::size_t> col(fields.size());
    std::size_t c = 0;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      col[i] = c;
      c += fields[i].count;
    }
    std::istringstream body(bytes.substr(pos));
    std::string line;
    std::vector<double> vals;
    std::size_t k = 0;
    while (k < points && std::getline(body, line)) {
      if (line.empty() || line == "\r") continue;
      std::istringstream ls(line);
      vals.clear();
      std::string tok;
      while (ls >> tok) vals.push_back(tok == "nan" || tok == "NaN" ? NAN : std::strtod(tok.c_str(), nullptr));
      if (vals.size() < c) fail(origin, "ascii point " + std::to_string(k) + " has too few values");
      double v[6] = {0, 0, 0, 0, 0, 0};
      for (int j = 0; j < 6; ++j)
        if (idx[j] >= 0) v[j] = vals[col[static_cast<std::size_t>(idx[j])]];
      push(v);
      ++k;
    }
    if (k < points) fail(origin, "ascii data holds fewer points than POINTS");
  } else {
    fail(origin, "DATA " + data_kind + " not supported (ascii and binary are)");
  }
}

void read_pcd(const std::string& path, PointCloud& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("PCD " + path + ": cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  parse_pcd(ss.str(), path, out);
}

void write_pcd(const std::string& path, const PointCloud& c) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("PCD " + path + ": cannot create the file");
  const std::size_t n = c.size();
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity ring t\n"
      << "SIZE 4 4 4 4 2 4\nTYPE F F F F U U\nCOUNT 1 1 1 1 1 1\nWIDTH " << n << "\nHEIGHT 1\n"
      << "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  std::vector<char> buf(n * 22);
  for (std::size_t i = 0; i < n; ++i) {
    char* p = buf.data() + i * 22;
    std::memcpy(p, &c.x[i], 4);
    std::memcpy(p + 4, &c.y[i], 4);
    std::memcpy(p + 8, &c.z[i], 4);
    std::memcpy(p + 12, &c.intensity[i], 4);
    std::memcpy(p + 16, &c.ring[i], 2);
    std::memcpy(p + 18, &c.t_offset_ns[i], 4);
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  if (!out) throw std::runtime_error("PCD " + path + ": write failed");
}

}  // namespace rt
