#include "config/config_loader.hpp"

#include "core/polygon.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <type_traits>

namespace rt {
namespace {

template <class T> struct is_std_array : std::false_type {};
template <class U, std::size_t N> struct is_std_array<std::array<U, N>> : std::true_type {};

std::string range_text(const FieldInfo& info) {
  std::ostringstream s;
  const bool lo = std::isfinite(info.min), hi = std::isfinite(info.max);
  if (lo && hi) s << " in [" << info.min << ", " << info.max << "]";
  else if (lo) s << " >= " << info.min;
  else if (hi) s << " <= " << info.max;
  if (info.unit[0] != '\0') s << " (" << info.unit << ")";
  return s.str();
}

template <class T> const char* type_name() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean (true or false)";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else if constexpr (std::is_same_v<T, std::vector<double>>) return "a list of numbers";
  else if constexpr (std::is_same_v<T, std::vector<std::array<double, 2>>>) return "a list of [x, y] pairs";
  else if constexpr (is_std_array<T>::value) return "a list of numbers of fixed length";
  else return "a value";
}

// Walks a config struct against a YAML map, collecting every error.
class YamlReader {
 public:
  YamlReader(const YAML::Node& node, std::string prefix, const std::string& file, std::vector<std::string>& errors,
             const std::set<std::string>& overridden, std::set<std::string>& given)
      : node_(node),
        prefix_(std::move(prefix)),
        file_(file),
        errors_(errors),
        overridden_(overridden),
        given_(given),
        errors_before_(errors.size()) {}

  template <class T> void field(const char* name, T& value, const FieldInfo& info) {
    seen_.insert(name);
    const YAML::Node n = node_[name];
    if (!n) return;
    const std::string path = prefix_ + name;
    given_.insert(path);
    try {
      read_value(n, value, info, path);
    } catch (const YAML::Exception&) {
      fail(n, path, std::string("expected ") + type_name<T>() + range_text(info) + ", got " + text(n));
    }
  }

  template <class E>
  void choice(const char* name, E& value, std::initializer_list<std::pair<std::string_view, E>> options, const FieldInfo& /*info*/) {
    seen_.insert(name);
    const YAML::Node n = node_[name];
    if (!n) return;
    given_.insert(prefix_ + name);
    const std::string got = n.IsScalar() ? n.Scalar() : text(n);
    for (const auto& [label, e] : options) {
      if (got == label) {
        value = e;
        return;
      }
    }
    std::string expected;
    for (const auto& [label, e] : options) expected += (expected.empty() ? "" : ", ") + std::string(label);
    fail(n, prefix_ + name, "expected one of " + expected + ", got " + got);
  }

  template <class S> void section(const char* name, S& sub, const char* /*doc*/) {
    seen_.insert(name);
    const YAML::Node n = node_[name];
    if (!n || n.IsNull()) return;
    if (!n.IsMap()) {
      fail(n, prefix_ + name, "expected a map of keys, got " + text(n));
      return;
    }
    YamlReader r(n, prefix_ + name + ".", file_, errors_, overridden_, given_);
    sub.visit(r);
    r.check_unknown();
    // Checks across fields (names that refer to other entries, counts): a
    // section may have validate(errors) giving (key below it, message) pairs.
    if constexpr (requires(std::vector<std::pair<std::string, std::string>> & e) { sub.validate(e); }) {
      if (r.errors_before_ == errors_.size()) {
        std::vector<std::pair<std::string, std::string>> problems;
        sub.validate(problems);
        for (const auto& [key, what] : problems) fail(node_at(n, key), prefix_ + name + "." + key, what);
      }
    }
  }

  template <class S> void list(const char* name, std::vector<S>& items, const char* /*doc*/) {
    seen_.insert(name);
    const YAML::Node n = node_[name];
    if (!n || n.IsNull()) return;
    if (!n.IsSequence()) {
      fail(n, prefix_ + name, "expected a list, got " + text(n));
      return;
    }
    items.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string path = prefix_ + name + "[" + std::to_string(i) + "]";
      if (!n[i].IsMap()) {
        fail(n[i], path, "expected a map of keys, got " + text(n[i]));
        continue;
      }
      S item{};
      YamlReader r(n[i], path + ".", file_, errors_, overridden_, given_);
      item.visit(r);
      r.check_unknown();
      items.push_back(std::move(item));
    }
  }

  void check_unknown() {
    if (!node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<a non-scalar key>");
      if (seen_.count(key) == 0) fail(kv.first, prefix_ + key, "unknown key");
    }
  }

 private:
  static std::string text(const YAML::Node& n) {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a map";
    return "an empty value";
  }

  // The key, or a section or list it is in, came from --set.
  bool set_by_override(const std::string& path) const {
    for (std::size_t i = 0; i <= path.size(); ++i) {
      if (i == path.size() || path[i] == '.' || path[i] == '[') {
        if (overridden_.count(path.substr(0, i)) != 0) return true;
      }
    }
    return false;
  }

  void fail(const YAML::Node& n, const std::string& path, const std::string& what) {
    std::ostringstream s;
    if (set_by_override(path)) {
      s << "--set";
    } else {
      s << file_;
      if (n.Mark().line >= 0) s << ":" << n.Mark().line + 1;
    }
    s << ": " << path << ": " << what;
    errors_.push_back(s.str());
  }

  bool in_range(const YAML::Node& n, double v, const FieldInfo& info, const std::string& path, const char* type) {
    if (!std::isfinite(v) || v < info.min || v > info.max) {
      fail(n, path, std::string("expected ") + type + range_text(info) + ", got " + text(n));
      return false;
    }
    return true;
  }

  template <class T> void read_value(const YAML::Node& n, T& value, const FieldInfo& info, const std::string& path) {
    if constexpr (std::is_same_v<T, bool>) {
      value = n.as<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      const auto v = n.as<long long>();
      if (in_range(n, static_cast<double>(v), info, path, type_name<T>())) value = static_cast<T>(v);
    } else if constexpr (std::is_floating_point_v<T>) {
      const auto v = n.as<double>();
      if (in_range(n, v, info, path, type_name<T>())) value = static_cast<T>(v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      // `key:` with nothing after it (or `--set key=`) is the empty string.
      if (n.IsNull()) {
        value.clear();
        return;
      }
      if (!n.IsScalar()) throw YAML::TypedBadConversion<std::string>(n.Mark());
      value = n.Scalar();
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      if (!n.IsSequence()) throw YAML::TypedBadConversion<double>(n.Mark());
      T out;
      for (const auto& e : n) {
        const double v = e.as<double>();
        if (!in_range(e, v, info, path, "numbers")) return;
        out.push_back(v);
      }
      value = std::move(out);
    } else if constexpr (std::is_same_v<T, std::vector<std::array<double, 2>>>) {
      if (!n.IsSequence()) throw YAML::TypedBadConversion<double>(n.Mark());
      T out;
      for (const auto& e : n) {
        if (!e.IsSequence() || e.size() != 2) {
          fail(e, path, "expected a list of [x, y] pairs, got " + text(e));
          return;
        }
        out.push_back({e[0].as<double>(), e[1].as<double>()});
      }
      if (info.polygon) {
        if (const std::string problem = polygon_problem(out); !problem.empty()) {
          fail(n, path, "expected a simple polygon of at least 3 [x, y] vertices: " + problem);
          return;
        }
      }
      value = std::move(out);
    } else if constexpr (is_std_array<T>::value) {
      if (!n.IsSequence() || n.size() != value.size()) {
        fail(n, path, "expected a list of " + std::to_string(value.size()) + " numbers" + range_text(info) + ", got " + text(n));
        return;
      }
      T out{};
      for (std::size_t i = 0; i < out.size(); ++i) {
        const double v = n[i].as<double>();
        if (!in_range(n[i], v, info, path, "numbers")) return;
        out[i] = static_cast<typename T::value_type>(v);
      }
      value = out;
    } else {
      static_assert(sizeof(T) == 0, "unsupported config field type");
    }
  }

  // The node at a key path like "approaches[1].origin" below n (n itself
  // where the path ends early), for the line of an error.
  static YAML::Node node_at(const YAML::Node& n, const std::string& key) {
    YAML::Node cur = n;
    std::size_t i = 0;
    while (i < key.size()) {
      std::size_t j = key.find_first_of(".[", i);
      if (j == std::string::npos) j = key.size();
      if (j > i) {
        const std::string k = key.substr(i, j - i);
        if (!cur.IsMap() || !cur[k]) return cur;
        cur = cur[k];
      }
      if (j < key.size() && key[j] == '[') {
        const std::size_t close = key.find(']', j);
        if (close == std::string::npos) return cur;
        const std::size_t idx = std::stoul(key.substr(j + 1, close - j - 1));
        if (!cur.IsSequence() || idx >= cur.size()) return cur;
        cur = cur[idx];
        j = close + 1;
      }
      i = j < key.size() && key[j] == '.' ? j + 1 : j;
    }
    return cur;
  }

  YAML::Node node_;
  std::string prefix_;
  const std::string& file_;
  std::vector<std::string>& errors_;
  const std::set<std::string>& overridden_;  // key paths set by --set
  std::set<std::string>& given_;             // key paths the file or --set gave
  std::set<std::string> seen_;
  std::size_t errors_before_ = 0;  // errors already there when this section began
};

std::string yaml_scalar(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

template <class T> std::string value_text(const T& value) {
  if constexpr (std::is_same_v<T, bool>) return value ? "true" : "false";
  else if constexpr (std::is_integral_v<T>) return std::to_string(value);
  else if constexpr (std::is_floating_point_v<T>) return yaml_scalar(static_cast<double>(value));
  else if constexpr (std::is_same_v<T, std::string>) {
    YAML::Emitter e;
    e << YAML::DoubleQuoted << value;
    return e.c_str();
  } else if constexpr (std::is_same_v<T, std::vector<std::array<double, 2>>>) {
    std::string s = "[";
    for (std::size_t i = 0; i < value.size(); ++i)
      s += (i ? ", [" : "[") + yaml_scalar(value[i][0]) + ", " + yaml_scalar(value[i][1]) + "]";
    return s + "]";
  } else {
    std::string s = "[";
    for (std::size_t i = 0; i < value.size(); ++i) s += (i ? ", " : "") + yaml_scalar(static_cast<double>(value[i]));
    return s + "]";
  }
}

// Flattens a config into path/value pairs; also emits YAML and the reference.
class Flattener {
 public:
  Flattener(std::vector<FlatEntry>& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}

  template <class T> void field(const char* name, const T& value, const FieldInfo& info) {
    out_.push_back({prefix_ + name, value_text(value), info.live});
  }
  template <class E>
  void choice(const char* name, const E& value, std::initializer_list<std::pair<std::string_view, E>> options,
              const FieldInfo& info) {
    std::string label = "?";
    for (const auto& [l, e] : options)
      if (e == value) label = std::string(l);
    out_.push_back({prefix_ + name, label, info.live});
  }
  template <class S> void section(const char* name, S& sub, const char* /*doc*/) {
    Flattener f(out_, prefix_ + name + ".");
    sub.visit(f);
  }
  template <class S> void list(const char* name, std::vector<S>& items, const char* /*doc*/) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      Flattener f(out_, prefix_ + name + "[" + std::to_string(i) + "].");
      items[i].visit(f);
    }
    if (items.empty()) out_.push_back({prefix_ + name, "[]", false});
  }

 private:
  std::vector<FlatEntry>& out_;
  std::string prefix_;
};

// Emits the effective config as YAML.
class Dumper {
 public:
  Dumper(YAML::Emitter& e, const std::map<std::string, std::string>& notes) : e_(e), notes_(notes) {}
  template <class T> void field(const char* name, const T& value, const FieldInfo& /*info*/) {
    e_ << YAML::Key << name << YAML::Value << YAML::Load(value_text(value));
    if (const auto it = notes_.find(prefix_ + name); it != notes_.end()) e_ << YAML::Comment(it->second);
  }
  template <class E>
  void choice(const char* name, const E& value, std::initializer_list<std::pair<std::string_view, E>> options,
              const FieldInfo& /*info*/) {
    for (const auto& [l, e] : options)
      if (e == value) e_ << YAML::Key << name << YAML::Value << std::string(l);
  }
  template <class S> void section(const char* name, S& sub, const char* /*doc*/) {
    e_ << YAML::Key << name << YAML::Value << YAML::BeginMap;
    const std::string outer = prefix_;
    prefix_ += std::string(name) + ".";
    sub.visit(*this);
    prefix_ = outer;
    e_ << YAML::EndMap;
  }
  template <class S> void list(const char* name, std::vector<S>& items, const char* /*doc*/) {
    e_ << YAML::Key << name << YAML::Value << YAML::BeginSeq;
    const std::string outer = prefix_;
    for (std::size_t i = 0; i < items.size(); ++i) {
      prefix_ = outer + name + "[" + std::to_string(i) + "].";
      e_ << YAML::BeginMap;
      items[i].visit(*this);
      e_ << YAML::EndMap;
    }
    prefix_ = outer;
    e_ << YAML::EndSeq;
  }

 private:
  YAML::Emitter& e_;
  const std::map<std::string, std::string>& notes_;
  std::string prefix_;  // key path of the section or list item being written
};

// Rows of the configuration reference.
class Referencer {
 public:
  Referencer(std::ostringstream& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  template <class T> void field(const char* name, const T& value, const FieldInfo& info) {
    row(name, type_word<T>(), value_text(value), info);
  }
  template <class E>
  void choice(const char* name, const E& value, std::initializer_list<std::pair<std::string_view, E>> options,
              const FieldInfo& info) {
    std::string labels, current;
    for (const auto& [l, e] : options) {
      labels += (labels.empty() ? "" : " \\| ") + std::string(l);
      if (e == value) current = std::string(l);
    }
    row(name, "one of " + labels, current, info);
  }
  template <class S> void section(const char* name, S& sub, const char* /*doc*/) {
    Referencer r(out_, prefix_ + name + ".");
    sub.visit(r);
  }
  template <class S> void list(const char* name, std::vector<S>& /*items*/, const char* doc) {
    out_ << "| `" << prefix_ << name << "` | list | [] | | | | " << doc << " |\n";
    S item{};
    Referencer r(out_, prefix_ + name + "[].");
    item.visit(r);
  }

 private:
  template <class T> static std::string type_word() {
    if constexpr (std::is_same_v<T, bool>) return "bool";
    else if constexpr (std::is_integral_v<T>) return "int";
    else if constexpr (std::is_floating_point_v<T>) return "number";
    else if constexpr (std::is_same_v<T, std::string>) return "string";
    else return "list";
  }
  void row(const char* name, const std::string& type, const std::string& def, const FieldInfo& info) {
    std::string range;
    if (std::isfinite(info.min) || std::isfinite(info.max)) {
      range = "[" + (std::isfinite(info.min) ? yaml_scalar(info.min) : std::string("-inf")) + ", " +
              (std::isfinite(info.max) ? yaml_scalar(info.max) : std::string("inf")) + "]";
    }
    out_ << "| `" << prefix_ << name << "` | " << type << " | `" << def << "` | " << info.unit << " | " << range << " | "
         << (info.live ? "yes" : "") << " | " << info.doc << " |\n";
  }
  std::ostringstream& out_;
  std::string prefix_;
};

// Applies "a.b.c=value" on a YAML tree, creating maps as needed.
void apply_override(YAML::Node root, const std::string& assignment, std::vector<std::string>& errors) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    errors.push_back("--set " + assignment + ": expected key.path=value");
    return;
  }
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    errors.push_back("--set " + assignment + ": value is not valid YAML: " + e.msg);
    return;
  }
  std::vector<std::string> keys;
  std::stringstream ss(path);
  for (std::string k; std::getline(ss, k, '.');) keys.push_back(k);
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node next = chain.back()[keys[i]];
    if (!next.IsMap()) {
      chain.back()[keys[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[keys[i]];
    }
    chain.push_back(next);
  }
  chain.back()[keys.back()] = value;
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

namespace {

DaemonConfig parse_config_unguarded(const std::string& yaml_text, const std::string& name,
                                    const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(name + ": expected a map of sections at the top level");

  std::vector<std::string> errors;
  std::set<std::string> overridden;
  for (const auto& o : overrides) {
    apply_override(root, o, errors);
    overridden.insert(o.substr(0, o.find('=')));
  }
  DaemonConfig config;
  YamlReader reader(root, "", name, errors, overridden, config.given);
  config.visit(reader);
  reader.check_unknown();
  if (!errors.empty()) {
    std::string msg = "invalid configuration:";
    for (const auto& e : errors) msg += "\n  " + e;
    throw ConfigError(msg);
  }
  return config;
}

}  // namespace

DaemonConfig parse_config(const std::string& yaml_text, const std::string& name, const std::vector<std::string>& overrides) {
  // Whatever yaml-cpp throws on odd input becomes a ConfigError naming the file.
  try {
    return parse_config_unguarded(yaml_text, name, overrides);
  } catch (const ConfigError&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": not a valid configuration: " + e.msg);
  }
}

DaemonConfig load_config(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) return parse_config(embedded_default_config(), kEmbeddedConfigName, overrides);
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the configuration file");
  std::stringstream buf;
  buf << in.rdbuf();
  return parse_config(buf.str(), path, overrides);
}

std::vector<FlatEntry> flatten_config(const DaemonConfig& config) {
  std::vector<FlatEntry> out;
  DaemonConfig copy = config;
  Flattener f(out, "");
  copy.visit(f);
  return out;
}

std::string dump_config(const DaemonConfig& config, const std::map<std::string, std::string>& notes) {
  DaemonConfig copy = config;
  YAML::Emitter e;
  e << YAML::BeginMap;
  Dumper d(e, notes);
  copy.visit(d);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string config_hash(const DaemonConfig& config) {
  std::string all;
  for (const auto& f : flatten_config(config)) all += f.path + "=" + f.value + "\n";
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a(all)));
  return buf;
}

std::vector<std::string> restart_only_changes(const DaemonConfig& a, const DaemonConfig& b) {
  const auto fa = flatten_config(a), fb = flatten_config(b);
  std::vector<std::string> changed;
  std::size_t i = 0;
  for (; i < fa.size() && i < fb.size(); ++i) {
    if (fa[i].path != fb[i].path) break;  // list lengths differ: structure changed
    if (fa[i].value != fb[i].value && !fa[i].live) changed.push_back(fa[i].path);
  }
  if (fa.size() != fb.size() || i != fa.size()) {
    // A list changed length; report its first differing key.
    if (i < fa.size() && !fa[i].live) changed.push_back(fa[i].path);
    else if (i < fb.size() && !fb[i].live) changed.push_back(fb[i].path);
  }
  return changed;
}

DaemonConfig merge_live_changes(const DaemonConfig& running, const DaemonConfig& next) {
  std::vector<std::string> live;
  for (const auto& f : flatten_config(next))
    if (f.live) live.push_back(f.path + "=" + f.value);
  return parse_config(dump_config(running), "<running config>", live);
}

std::string config_reference_markdown() {
  std::ostringstream out;
  out << "| key | type | default | unit | range | live | meaning |\n|---|---|---|---|---|---|---|\n";
  DaemonConfig config;
  Referencer r(out, "");
  config.visit(r);
  return out.str();
}

}  // namespace rt
