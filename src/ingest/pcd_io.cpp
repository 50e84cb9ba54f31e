#include "ingest/pcd_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace rt {
namespace {

[[noreturn]] void fail(const std::string& origin, const std::string& what) {
  throw std::runtime_error("PCD " + origin + ": " + what);
}

// The value types a PCD field may have (TYPE x SIZE).
enum class Kind : std::uint8_t { kF4, kF8, kU1, kU2, kU4, kU8, kI1, kI2, kI4, kI8 };

struct Field {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::size_t count = 1;
  std::size_t offset = 0;  // byte offset in a binary point
  Kind kind = Kind::kF4;
};

bool kind_of(char type, std::size_t size, Kind& k) {
  switch (type) {
    case 'F':
      if (size == 4) {
        k = Kind::kF4;
        return true;
      }
      if (size == 8) {
        k = Kind::kF8;
        return true;
      }
      return false;
    case 'U':
      switch (size) {
        case 1: k = Kind::kU1; return true;
        case 2: k = Kind::kU2; return true;
        case 4: k = Kind::kU4; return true;
        case 8: k = Kind::kU8; return true;
        default: return false;
      }
    case 'I':
      switch (size) {
        case 1: k = Kind::kI1; return true;
        case 2: k = Kind::kI2; return true;
        case 4: k = Kind::kI4; return true;
        case 8: k = Kind::kI8; return true;
        default: return false;
      }
    default: return false;
  }
}

// A value of type Src as the column type Dst: floats as they are, integers
// clamped to the column's range (NaN: 0).
template <class Dst, class Src> Dst convert(Src v) {
  if constexpr (std::is_floating_point_v<Dst>) {
    return static_cast<Dst>(v);
  } else if constexpr (std::is_floating_point_v<Src>) {
    if (!(v > 0)) return 0;  // negative or NaN
    return v >= static_cast<Src>(std::numeric_limits<Dst>::max()) ? std::numeric_limits<Dst>::max() : static_cast<Dst>(v);
  } else {
    if constexpr (std::is_signed_v<Src>) {
      if (v < 0) return 0;
    }
    using U = std::make_unsigned_t<Src>;
    return static_cast<U>(v) > std::numeric_limits<Dst>::max() ? std::numeric_limits<Dst>::max() : static_cast<Dst>(v);
  }
}

template <class Dst, class Src> void copy_column(Dst* dst, const std::uint8_t* at, std::size_t step, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) {
    Src v;
    std::memcpy(&v, at + k * step, sizeof v);
    dst[k] = convert<Dst, Src>(v);
  }
}

// One output column from element k of a field at at + k * step, for k < n.
template <class Dst> void copy_column(Dst* dst, const std::uint8_t* at, std::size_t step, std::size_t n, Kind kind) {
  switch (kind) {
    case Kind::kF4: return copy_column<Dst, float>(dst, at, step, n);
    case Kind::kF8: return copy_column<Dst, double>(dst, at, step, n);
    case Kind::kU1: return copy_column<Dst, std::uint8_t>(dst, at, step, n);
    case Kind::kU2: return copy_column<Dst, std::uint16_t>(dst, at, step, n);
    case Kind::kU4: return copy_column<Dst, std::uint32_t>(dst, at, step, n);
    case Kind::kU8: return copy_column<Dst, std::uint64_t>(dst, at, step, n);
    case Kind::kI1: return copy_column<Dst, std::int8_t>(dst, at, step, n);
    case Kind::kI2: return copy_column<Dst, std::int16_t>(dst, at, step, n);
    case Kind::kI4: return copy_column<Dst, std::int32_t>(dst, at, step, n);
    case Kind::kI8: return copy_column<Dst, std::int64_t>(dst, at, step, n);
  }
}

// One ascii value of a field of kind k, parsed as PCL parses it (a float
// field straight to float, so both round the decimal text alike).
bool parse_ascii(const char* b, const char* e, Kind k, double& v) {
  if (k == Kind::kF4) {
    float f = 0;
    const auto r = std::from_chars(b, e, f);
    if (r.ec == std::errc{} && r.ptr == e) {
      v = f;
      return true;
    }
  } else if (k == Kind::kF8) {
    const auto r = std::from_chars(b, e, v);
    if (r.ec == std::errc{} && r.ptr == e) return true;
  } else {
    long long i = 0;
    const auto r = std::from_chars(b, e, i);
    if (r.ec == std::errc{} && r.ptr == e) {
      v = static_cast<double>(i);
      return true;
    }
  }
  // Anything else a number: "+1", "1e3" in an integer field, "nan", "NaN", "-inf".
  std::string tok(b, e);
  char* end = nullptr;
  v = std::strtod(tok.c_str(), &end);
  return end != tok.c_str() && *end == '\0';
}

int field_index(const std::vector<Field>& fs, std::initializer_list<const char*> names) {
  for (const char* n : names)
    for (std::size_t i = 0; i < fs.size(); ++i)
      if (fs[i].name == n) return static_cast<int>(i);
  return -1;
}

// LZF (liblzf's format, which PCD binary_compressed uses): a control byte
// below 32 starts a run of ctrl + 1 literal bytes; otherwise its top 3 bits
// are a length (7: plus the next byte) and a back reference of length + 2
// bytes follows, at distance ((ctrl & 31) << 8 | next byte) + 1.
bool lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out, std::size_t out_size) {
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t len = ctrl + 1U;
      if (ip + len > in_size || op + len > out_size) return false;
      std::memcpy(out + op, in + ip, len);
      ip += len;
      op += len;
    } else {
      std::size_t len = ctrl >> 5U;
      if (len == 7) {
        if (ip >= in_size) return false;
        len += in[ip++];
      }
      if (ip >= in_size) return false;
      const std::size_t dist = ((static_cast<std::size_t>(ctrl & 31U) << 8U) | in[ip++]) + 1U;
      len += 2;
      if (dist > op || op + len > out_size) return false;
      const std::uint8_t* ref = out + op - dist;
      for (std::size_t k = 0; k < len; ++k) out[op + k] = ref[k];  // may overlap: byte by byte
      op += len;
    }
  }
  return op == out_size;
}

// Where the output columns come from: x, y, z, intensity, ring, t.
constexpr int kTargets = 6;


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
          f.type = v.size() == 1 ? v[0] : '?';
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
    if (!kind_of(f.type, f.size, f.kind))
      fail(origin, "field '" + f.name + "': TYPE " + std::string(1, f.type) + " with SIZE " + std::to_string(f.size) +
                       " is not a PCD type (expected F 4|8, U 1|2|4|8 or I 1|2|4|8)");
    f.offset = stride;
    stride += f.size * f.count;
  }
  const int ix = field_index(fields, {"x"}), iy = field_index(fields, {"y"}), iz = field_index(fields, {"z"});
  if (ix < 0 || iy < 0 || iz < 0) fail(origin, "fields x, y, z are required");
  const int ii = field_index(fields, {"intensity", "reflectivity", "i"});
  const int ir = field_index(fields, {"ring", "channel", "laser_id"});
  const int it = field_index(fields, {"t", "time", "timestamp", "time_stamp"});
  if (points > (1U << 26)) fail(origin, "POINTS too large");
  const int idx[kTargets] = {ix, iy, iz, ii, ir, it};
  const std::size_t body = bytes.size() - pos;
  const auto* base = reinterpret_cast<const std::uint8_t*>(bytes.data() + pos);

  // Element k of field f lies at data + block[f] + k * step[f]: one point
  // after another (binary), or one field after another (binary_compressed).
  auto decode_binary = [&](const std::uint8_t* data, bool by_field) {
    out.resize(points);
    // Column by column, each a loop over one field of one type.
    auto column = [&](int j, auto* dst) {
      if (idx[j] < 0) {
        std::fill(dst, dst + points, std::remove_pointer_t<decltype(dst)>{});
        return;
      }
      const Field& f = fields[static_cast<std::size_t>(idx[j])];
      copy_column(dst, data + (by_field ? f.offset * points : f.offset), by_field ? f.size * f.count : stride, points, f.kind);
    };
    column(0, out.x.data());
    column(1, out.y.data());
    column(2, out.z.data());
    column(3, out.intensity.data());
    column(4, out.ring.data());
    column(5, out.t_offset_ns.data());
    // Points with a non-finite coordinate are dropped (PCL keeps them, marked by NaN).
    std::size_t n = 0;
    for (std::size_t k = 0; k < points; ++k) {
      const bool keep = std::isfinite(out.x[k]) && std::isfinite(out.y[k]) && std::isfinite(out.z[k]);
      if (keep && n != k) {
        out.x[n] = out.x[k];
        out.y[n] = out.y[k];
        out.z[n] = out.z[k];
        out.intensity[n] = out.intensity[k];
        out.ring[n] = out.ring[k];
        out.t_offset_ns[n] = out.t_offset_ns[k];
      }
      n += keep ? 1 : 0;
    }
    out.truncate(n);
  };

  if (data_kind == "binary") {
    if (points > 0 && body / points < stride) fail(origin, "binary data shorter than POINTS x point size");
    decode_binary(base, false);
  } else if (data_kind == "binary_compressed") {
    if (body < 8) fail(origin, "binary_compressed data shorter than its 8-byte size header");
    std::uint32_t packed = 0, unpacked = 0;
    std::memcpy(&packed, base, 4);
    std::memcpy(&unpacked, base + 4, 4);
    if (packed > body - 8) fail(origin, "binary_compressed data shorter than its compressed size " + std::to_string(packed));
    if (static_cast<std::size_t>(unpacked) != points * stride)
      fail(origin, "binary_compressed holds " + std::to_string(unpacked) +
                       " bytes, expected POINTS x point size = " + std::to_string(points * stride));
    thread_local std::vector<std::uint8_t> plain;
    plain.resize(std::max<std::size_t>(unpacked, 1));
    if (unpacked > 0 && !lzf_decompress(base + 8, packed, plain.data(), unpacked))
      fail(origin, "binary_compressed data is corrupt (LZF)");
    decode_binary(plain.data(), true);
  } else if (data_kind == "ascii") {
    // The target (0..5) of each ascii column, -1 = not read.
    std::vector<int> target;
    std::vector<Kind> kind;
    for (const Field& f : fields)
      for (std::size_t c = 0; c < f.count; ++c) {
        target.push_back(-1);
        kind.push_back(f.kind);
      }
    for (int j = 0; j < kTargets; ++j)
      if (idx[j] >= 0) {
        std::size_t col = 0;
        for (int q = 0; q < idx[j]; ++q) col += fields[static_cast<std::size_t>(q)].count;
        target[col] = j;
      }
    const std::size_t columns = target.size();
    // Every point takes at least two bytes, so a lying POINTS cannot make us over-reserve.
    out.reserve(std::min(points, body / 2));
    const char* p = bytes.data() + pos;
    const char* const end = bytes.data() + bytes.size();
    std::size_t k = 0;
    while (k < points && p < end) {
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      if (eol == nullptr) eol = end;
      double v[kTargets] = {0, 0, 0, 0, 0, 0};
      std::size_t col = 0;
      const char* q = p;
      for (;;) {
        while (q < eol && (*q == ' ' || *q == '\t' || *q == '\r')) ++q;
        if (q >= eol) break;
        const char* t = q;
        while (q < eol && *q != ' ' && *q != '\t' && *q != '\r') ++q;
        if (col < columns && target[col] >= 0 && !parse_ascii(t, q, kind[col], v[target[col]]))
          fail(origin, "ascii point " + std::to_string(k) + ": '" + std::string(t, q) + "' is not a number");
        ++col;
      }
      p = eol + 1;
      if (col == 0) continue;  // a blank line
      if (col < columns) fail(origin, "ascii point " + std::to_string(k) + " has too few values");
      if (std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])) {
        out.push_back(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]), static_cast<float>(v[3]),
                      static_cast<std::uint16_t>(std::isfinite(v[4]) ? std::clamp(v[4], 0.0, 65535.0) : 0.0),
                      static_cast<std::uint32_t>(std::isfinite(v[5]) ? std::clamp(v[5], 0.0, 4294967295.0) : 0.0));
      }
      ++k;
    }
    if (k < points) fail(origin, "ascii data holds fewer points than POINTS");
  } else {
    fail(origin, "DATA " + data_kind + " not supported (ascii, binary and binary_compressed are)");
  }
}

void read_pcd(const std::string& path, PointCloud& out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw std::runtime_error("PCD " + path + ": cannot open the file");
  // One buffer per thread, reused from file to file, read at once.
  // (Not cleared: a resize writes only what grows.)
  thread_local std::string bytes;
  bool error = std::fseek(f, 0, SEEK_END) != 0;
  const long size = error ? -1 : std::ftell(f);
  error = error || size < 0 || std::fseek(f, 0, SEEK_SET) != 0;
  if (!error) {
    bytes.resize(static_cast<std::size_t>(size));
    error = std::fread(bytes.data(), 1, bytes.size(), f) != bytes.size();
  }
  std::fclose(f);
  if (error) throw std::runtime_error("PCD " + path + ": read failed");
  parse_pcd(bytes, path, out);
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
