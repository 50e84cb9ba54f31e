// The animated page of a recording: self-contained, and it renders a frame in
// headless Chromium (Debian's `chromium`; skipped with a message when absent).
#include <catch2/catch.hpp>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "eval/recording_page.hpp"

namespace fs = std::filesystem;

namespace {
std::vector<rt::eval::TrackFrame> small_recording() {
  std::vector<rt::eval::TrackFrame> t;
  for (int k = 0; k < 20; ++k) {
    rt::eval::TrackFrame f;
    f.frame = k;
    f.stamp = 1700000000.0 + 0.1 * k;
    for (int i = 0; i < 3; ++i) {
      rt::eval::TrackObject o;
      o.id = 10 + i;
      o.x = 5 + k * 0.5;
      o.y = -3 + 3 * i;
      o.l = 4.5;
      o.w = 1.8;
      o.vx = 5;
      o.existence = 0.8;
      o.cls = rt::ObjectClass::kCar;
      f.objects.push_back(o);
    }
    t.push_back(f);
  }
  return t;
}

std::string run(const std::string& cmd) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  if (!p) return out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p.get()) != nullptr) out += buf.data();
  return out;
}
}  // namespace

TEST_CASE("recording page: self-contained, data embedded, no external resources", "[eval][html]") {
  auto tracks = small_recording();
  tracks[3].objects[0].cls = rt::ObjectClass::kTruck;
  const auto page = rt::eval::recording_html(tracks, {}, "test </script> title");
  CHECK(page.find("<canvas") != std::string::npos);
  CHECK(page.find("\"frames\"") != std::string::npos);
  CHECK(page.find("src=") == std::string::npos);  // no external scripts or images
  CHECK(page.find("href=") == std::string::npos);
  CHECK(page.find("test </script> title") == std::string::npos);  // the title cannot close the script
  CHECK(page.find("rendered frame") != std::string::npos);
}

TEST_CASE("recording page: loads in headless Chromium and renders a frame", "[eval][html][chromium]") {
  if (!fs::exists("/usr/bin/chromium")) {
    WARN("SKIPPED: /usr/bin/chromium is not installed (Debian package 'chromium', see tools/install-deps.sh)");
    return;
  }
  const auto dir = fs::temp_directory_path() / "rt_page_test";
  fs::create_directories(dir);
  const auto html = dir / "page.html";
  {
    std::ofstream out(html);
    out << rt::eval::recording_html(small_recording(), {}, "headless check");
  }
  const auto profile = dir / "profile";
  const std::string cmd =
      "/usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --user-data-dir=" +
      profile.string() + " --dump-dom file://" + html.string() + "#paused 2>/dev/null";  // paused: stays on frame 0
  const auto dom = run(cmd);
  INFO(dom.substr(0, 2000));
  CHECK(dom.find("rendered frame 0 of 20, 3 tracks") != std::string::npos);
  CHECK(dom.find("data-rendered=\"0\"") != std::string::npos);
  CHECK(dom.find("<div id=\"status\">error") == std::string::npos);
  // The canvas has content: the wedge, three boxes, labels (thousands of pixels).
  const auto k = dom.find("data-ink=\"");
  REQUIRE(k != std::string::npos);
  CHECK(std::stol(dom.substr(k + 10)) > 2000);
  fs::remove_all(dir);
}
