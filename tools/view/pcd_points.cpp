#include "pcd_points.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rt::view {

std::vector<float> read_pcd_xyz(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the PCD file");
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  std::size_t points = 0;
  std::string data, line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "FIELDS") {
      for (std::string f; s >> f;) fields.push_back(f);
    } else if (key == "SIZE") {
      for (int v; s >> v;) sizes.push_back(v);
    } else if (key == "TYPE") {
      for (char c; s >> c;) types.push_back(c);
    } else if (key == "COUNT") {
      for (int v; s >> v;) counts.push_back(v);
    } else if (key == "POINTS") {
      s >> points;
    } else if (key == "DATA") {
      s >> data;
      break;
    }
  }
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size() || counts.size() != fields.size())
    throw std::runtime_error(path + ": PCD header lacks FIELDS/SIZE/TYPE");
  int ix = -1, iy = -1, iz = -1;
  std::vector<std::size_t> offset(fields.size(), 0);
  std::size_t stride = 0, col = 0;
  std::vector<std::size_t> column(fields.size(), 0);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    offset[i] = stride;
    column[i] = col;
    stride += static_cast<std::size_t>(sizes[i] * counts[i]);
    col += static_cast<std::size_t>(counts[i]);
    if (fields[i] == "x") ix = static_cast<int>(i);
    if (fields[i] == "y") iy = static_cast<int>(i);
    if (fields[i] == "z") iz = static_cast<int>(i);
  }
  if (ix < 0 || iy < 0 || iz < 0) throw std::runtime_error(path + ": PCD has no x y z fields");
  for (const int i : {ix, iy, iz})
    if (types[static_cast<std::size_t>(i)] != 'F' || sizes[static_cast<std::size_t>(i)] != 4)
      throw std::runtime_error(path + ": x y z must be float32");
  std::vector<float> out;
  out.reserve(points * 3);
  if (data == "ascii") {
    for (std::size_t p = 0; p < points && std::getline(in, line); ++p) {
      std::istringstream s(line);
      std::vector<float> v(col);
      for (auto& x : v) s >> x;
      for (const int i : {ix, iy, iz}) out.push_back(v[column[static_cast<std::size_t>(i)]]);
    }
  } else if (data == "binary") {
    std::vector<char> buf(stride);
    for (std::size_t p = 0; p < points && in.read(buf.data(), static_cast<std::streamsize>(stride)); ++p) {
      for (const int i : {ix, iy, iz}) {
        float f;
        std::memcpy(&f, buf.data() + offset[static_cast<std::size_t>(i)], 4);
        out.push_back(f);
      }
    }
  } else {
    throw std::runtime_error(path + ": PCD DATA '" + data + "' is not supported (ascii or binary)");
  }
  return out;
}

}  // namespace rt::view
