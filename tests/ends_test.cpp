// Every reading loop of the file formats ends. Each reader runs here on small
// inputs under a watchdog: one that has not returned within kDeadlineS ends
// the test process at once, with a message and exit status 3, instead of
// holding ctest until the test's TIMEOUT (120 s to 300 s). The mutation runs
// of the file formats found each loop below made endless (a read of 0 bytes
// at a time, a trim that removes nothing, a line position that does not
// move, an end of file not seen); those mutants were killed only by the
// tests' timeouts, which every part of a run judges again. This file is the
// first of the unit tests, so that ctest, which runs tests in their
// numbered order, reaches these before a slower test that would hang.
#include <catch2/catch.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>
#include "octoguard/io/json.h"
#include "octoguard/io/scene_file.h"
#include "octoguard/io/trace.h"
#include "octoguard/io/waypoints.h"
#ifdef OCTOGUARD_HAVE_URDF
#include <random>
#include "octoguard/io/urdf.h"
#include "urdf/mesh.h"
#endif

using namespace octoguard;
namespace fs = std::filesystem;

namespace {

// Far above what these inputs take in any build (a few milliseconds, the
// coverage build included), far below the tests' TIMEOUT.
constexpr double kDeadlineS = 10.0;

// Runs f() and returns its result; ends the process if it does not return in time.
template <class F>
auto Ends(const char* what, F&& f) {
  std::mutex mu;
  std::condition_variable cv;
  bool done = false;
  std::thread dog([&] {
    std::unique_lock<std::mutex> lock(mu);
    if (!cv.wait_for(lock, std::chrono::duration<double>(kDeadlineS), [&] { return done; })) {
      std::fprintf(stderr, "FAILED: %s did not return within %g s: a loop that does not end\n", what, kDeadlineS);
      std::fflush(stderr);
      std::_Exit(3);
    }
  });
  struct Release {
    std::mutex& mu;
    std::condition_variable& cv;
    bool& done;
    std::thread& dog;
    ~Release() {
      {
        std::lock_guard<std::mutex> lock(mu);
        done = true;
      }
      cv.notify_one();
      dog.join();
    }
  } release{mu, cv, done, dog};
  return f();
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(OCTOGUARD_BINARY_DIR) / "ends_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

// Every line of a LineSource, or its error.
std::vector<std::string> Lines(LineSource& in, std::string* error) {
  std::vector<std::string> out;
  std::string_view line;
  for (;;) {
    auto r = in.Next(&line);
    if (!r) {
      *error = r.error().message;
      return out;
    }
    if (!r.value()) return out;
    out.emplace_back(line);
  }
}

const char* const kArm = R"({"workspace": {"origin_m": [-4, -4, -4], "edge_m": 8},
  "octree": {"split_threshold": 2},
  "timing": {"cycle_s": 0.002, "latency_s": 0.002, "braking_s": 0.02},
  "robots": [{"name": "arm", "max_speed_mps": 1.0,
    "links": [{"name": "base"},
              {"name": "l1", "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": [0.5, 0, 0], "radius_m": 0.06}]}],
    "joints": [{"name": "j1", "type": "revolute", "parent": "base", "child": "l1", "origin": {"xyz_m": [0, 0, 0.3]},
                "axis": [0, 0, 1], "lower": -3, "upper": 3, "velocity": 1}]}],
  "objects": []})";

}  // namespace

TEST_CASE("ends: the JSON reader on strings of multi-byte UTF-8 and on strings cut or bad inside a character", "[ends][json]") {
  const auto good = Ends("json::Parse of valid UTF-8", [] { return json::Parse("{\"a\": \"\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80 x\"}"); });
  INFO((good ? std::string() : good.error().message));
  REQUIRE(good);
  CHECK(good.value().Find("a")->string == "\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80 x");
  for (const char* bad : {"{\"a\": \"\xC3(\"}", "{\"a\": \"\xF0\x9F\x98\"}", "{\"a\": \"\xE2\x82\"", "\"\xFF\""}) {
    INFO(bad);
    const auto r = Ends("json::Parse of invalid UTF-8", [&] { return json::Parse(bad); });
    REQUIRE_FALSE(r);
    CHECK(r.error().message.find("UTF-8") != std::string::npos);
  }
}

TEST_CASE("ends: files are read to their end in 64 KiB pieces, a piece's edge and an empty file included", "[ends][scene]") {
  // Sizes around the reader's 64 KiB piece: one under, exactly one, one over, two and a bit.
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{65535}, std::size_t{65536}, std::size_t{65537},
                              std::size_t{140000}}) {
    INFO(n);
    std::string text(n, ' ');
    for (std::size_t i = 0; i < n; i += 997) text[i] = static_cast<char>('a' + i % 26);
    const std::string path = Write("read_" + std::to_string(n) + ".txt", text);
    const auto r = Ends("ReadFile", [&] { return ReadFile(path); });
    INFO((r ? std::string() : r.error().message));
    REQUIRE(r);
    CHECK(r.value() == text);
  }
  // A scene padded past two pieces loads as the scene it is.
  const std::string path = Write("arm.json", std::string(kArm) + std::string(150000, ' ') + "\n");
  const auto s = Ends("LoadScene", [&] { return LoadScene(path); });
  INFO((s ? std::string() : s.error().message));
  REQUIRE(s);
  CHECK(s.value().robots.size() == 1);
}

TEST_CASE("ends: CSV fields are trimmed of any run of spaces and tabs and CRs, and every line of a file or a text is read once", "[ends][trace]") {
  std::vector<std::string_view> f;
  Ends("SplitCsv", [&] {
    SplitCsv(" \t a\t \t, b \r\r\t ,\t\tc\t\r\r", &f);
    return 0;
  });
  REQUIRE(f.size() == 3);
  CHECK(f[0] == "a");
  CHECK(f[1] == "b");
  CHECK(f[2] == "c");
  Ends("SplitCsv of blanks", [&] {
    SplitCsv(" \t\r,\t \r ", &f);
    return 0;
  });
  REQUIRE(f.size() == 2);
  CHECK(f[0].empty());
  CHECK(f[1].empty());
  // Lines across the file reader's 64 KiB pieces: a long line over a piece's
  // edge, empty lines, and a last line with and without its newline.
  const std::string long_line(70000, 'x');
  const std::vector<std::string> lines = {"t,a", "", "1,2", long_line, "", "3,4"};
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  for (const bool last_newline : {true, false}) {
    INFO(last_newline);
    const std::string body = last_newline ? text : text.substr(0, text.size() - 1);
    const std::string path = Write(last_newline ? "lines_nl.csv" : "lines.csv", body);
    std::string error;
    const auto from_file = Ends("LineSource of a file", [&] {
      auto in = LineSource::OpenFile(path);
      if (!in) {
        error = in.error().message;
        return std::vector<std::string>{};
      }
      return Lines(in.value(), &error);
    });
    INFO(error);
    CHECK(error.empty());
    CHECK(from_file == lines);
    const auto from_text = Ends("LineSource of a text", [&] {
      LineSource in = LineSource::OfText(body, "lines.csv");
      return Lines(in, &error);
    });
    CHECK(error.empty());
    CHECK(from_text == lines);
  }
  // An empty file has no line.
  std::string error;
  const std::string empty = Write("empty.csv", "");
  const auto none = Ends("LineSource of an empty file", [&] {
    auto in = LineSource::OpenFile(empty);
    return in ? Lines(in.value(), &error) : std::vector<std::string>{"(not opened)"};
  });
  CHECK(error.empty());
  CHECK(none.empty());
}

TEST_CASE("ends: waypoints padded to a number of cycles, and a negative hold refused", "[ends][waypoints]") {
  auto parsed = ParseScene(kArm, "arm.json");
  INFO((parsed ? std::string() : parsed.error().message));
  REQUIRE(parsed);
  const Scene scene = parsed.value();
  const auto rows = [&](const std::string& text, long cycles, long* n) {
    return Ends("InterpolateWaypoints", [&] {
      LineSource in = LineSource::OfText(text, "w.csv");
      *n = 0;
      return InterpolateWaypoints(scene, in, "w.csv", cycles, [&](double, const std::vector<double>&) { ++*n; });
    });
  };
  const std::string head = "arm/j1,hold_s\n";
  long n = 0;
  const auto whole = rows(head + "0,0\n0.01,0\n", 0, &n);
  INFO((whole ? std::string() : whole.error().message));
  REQUIRE(whole);
  const long made = n;
  REQUIRE(made > 1);
  for (const long cycles : {1L, made - 1, made, made + 1, made + 50}) {
    INFO(cycles);
    const auto r = rows(head + "0,0\n0.01,0\n", cycles, &n);
    REQUIRE(r);
    CHECK(n == cycles);
    CHECK(r.value().rows == cycles);
  }
  for (const char* hold : {"-1", "-0.5", "-1e-300"}) {
    INFO(hold);
    const auto r = rows(head + "0," + hold + "\n0.01,0\n", 0, &n);
    REQUIRE_FALSE(r);
    CHECK(r.error().message.find("hold_s") != std::string::npos);
  }
}

#ifdef OCTOGUARD_HAVE_URDF
TEST_CASE("ends: a URDF file is read to its end, one over the reader's piece included", "[ends][urdf]") {
  const std::string head = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n";
  const std::string body =
      "<link name=\"a\"/>\n<link name=\"b\"><collision><geometry><sphere radius=\"0.1\"/></geometry></collision></link>\n"
      "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>"
      "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n</robot>\n";
  for (const std::size_t pad : {std::size_t{0}, std::size_t{70000}}) {
    INFO(pad);
    const std::string path = Write("r" + std::to_string(pad) + ".urdf", head + "<!--" + std::string(pad, ' ') + "-->\n" + body);
    const auto r = Ends("ImportUrdf", [&] { return ImportUrdf(path, {}); });
    INFO((r ? std::string() : r.error().message));
    REQUIRE(r);
    CHECK(r.value().robot.joints.size() == 1);
  }
}

TEST_CASE("ends: a fit of 3 000 vertices, the smallest enclosing circle in expected linear time", "[ends][urdf]") {
  // Welzl's circle restarts at each point outside the circle so far: with
  // the points shuffled that is expected linear work, and cubic when the
  // test "inside" fails on points that are inside (found by mutation: the
  // circle's tolerance made 0 held the imports of the robots for 300 s).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> v;
  for (int i = 0; i < 3000; ++i) {
    const double a = 2 * M_PI * u(rng), z = 0.3 * u(rng);
    v.emplace_back(0.05 * std::cos(a), 0.05 * std::sin(a), z);
  }
  const auto fit = Ends("FitPrimitive", [&] { return urdf_detail::FitPrimitive(v); });
  CHECK(std::string(fit.kind) == "capsule");
  CHECK(fit.shape.radius <= 0.05 * (1 + 1e-6));
  CHECK(fit.shape.radius >= 0.05);
  for (const Vec3& x : v) {
    Primitive pt;
    pt.a = pt.b = x;
    REQUIRE(CoreDistance(pt, fit.shape).lower <= fit.shape.radius);
  }
}
#endif
