// The observer's config structs describe themselves through visit()
// (core/config_fields.hpp): every field has a doc, and every default lies in
// its declared range. A generic visitor stands in for the config room's reader.
#include <catch2/catch.hpp>

#include <array>
#include <initializer_list>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "detect/detection_config.hpp"
#include "geo/georef_config.hpp"
#include "preprocess/preprocess_config.hpp"
#include "track/tracking_config.hpp"

namespace {

struct SchemaCheck {
  std::vector<std::string> problems;
  int fields = 0;
  std::string prefix;

  template <class T> void field(const char* name, T& value, const rt::FieldInfo& info) {
    ++fields;
    const std::string key = prefix + name;
    if (std::string(info.doc).empty()) problems.push_back(key + ": no doc");
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      const auto v = static_cast<double>(value);
      if (v < info.min || v > info.max) problems.push_back(key + ": default outside [min, max]");
    }
  }
  template <class E, class Pairs> void choice(const char* name, E& value, const Pairs& options, const rt::FieldInfo& info) {
    ++fields;
    bool found = false;
    for (const auto& o : options) found = found || o.second == value;
    if (!found) problems.push_back(prefix + name + ": default not among the choices");
    if (std::string(info.doc).empty()) problems.push_back(prefix + name + ": no doc");
  }
  template <class E>
  void choice(const char* name, E& value, std::initializer_list<std::pair<const char*, E>> options, const rt::FieldInfo& info) {
    choice<E, std::initializer_list<std::pair<const char*, E>>>(name, value, options, info);
  }
  template <class S> void section(const char* name, S& s, const char* doc) {
    if (std::string(doc).empty()) problems.push_back(prefix + name + ": no doc");
    const std::string saved = prefix;
    prefix += std::string(name) + ".";
    s.visit(*this);
    prefix = saved;
  }
  template <class S> void list(const char* name, std::vector<S>& items, const char* doc) {
    if (std::string(doc).empty()) problems.push_back(prefix + name + ": no doc");
    S probe{};  // the element type's own schema, whether or not the list is empty
    section(name, probe, doc);
    for (S& s : items) section(name, s, doc);
  }
};

template <class C> void check(C c, int min_fields) {
  SchemaCheck v;
  c.visit(v);
  INFO(v.problems.size() << " problems, first: " << (v.problems.empty() ? "" : v.problems.front()));
  CHECK(v.problems.empty());
  CHECK(v.fields >= min_fields);
}

}  // namespace

TEST_CASE("Observer configs: every field documented, every default in range", "[config]") {
  check(rt::PreprocessConfig{}, 7);
  check(rt::DetectionConfig{}, 10);
  rt::TrackingConfig t;
  rt::MapArea a;
  a.vertices = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}};
  t.areas.push_back(a);
  check(t, 50);
  check(rt::GeorefConfig{}, 4);
  // The existence weights sum to one, so p_e stays a probability.
  double s = 0.0;
  for (double w : t.existence_weights) s += w;
  CHECK(s == Approx(1.0));
}
