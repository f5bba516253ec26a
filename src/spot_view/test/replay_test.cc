// BuildReplayHtml / WriteReplay on the committed real fallen run (test/data/fell_run): the
// page inlines the log exactly (float32 of every logged value), the HTML cannot be broken by
// its data, and a malformed run folder is refused naming the file and field.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <zlib.h>

#include "spot_view/replay.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kRun = fs::path(SPOT_VIEW_TEST_DATA) / "fell_run";

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

/// A copy of the fixture run in a fresh folder of the test output.
fs::path CopyRun(const std::string& name) {
  const fs::path d = fs::path(SPOT_VIEW_TEST_OUT) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  for (const char* f : {"sim.csv", "summary.json", "terrain.json", "plan.json"}) fs::copy_file(kRun / f, d / f);
  return d;
}

std::vector<unsigned char> DecodeBase64(const std::string& s) {
  std::vector<unsigned char> out;
  unsigned acc = 0;
  int bits = 0;
  for (char c : s) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else break;
    acc = (acc << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 0xff));
    }
  }
  return out;
}

// The page's log bytes back to plain float32 (little endian, column after column): zlib
// inflate, then per column the 4 byte planes joined and the row differences summed
// (spot_view's encoding "u32-delta-planes-deflate", written independently here).
std::vector<unsigned char> InflateLog(const std::vector<unsigned char>& z, std::size_t rows, std::size_t cols) {
  std::vector<unsigned char> planes(rows * cols * 4);
  uLongf size = static_cast<uLongf>(planes.size());
  EXPECT_EQ(uncompress(planes.data(), &size, z.data(), static_cast<uLong>(z.size())), Z_OK);
  EXPECT_EQ(size, planes.size());
  std::vector<unsigned char> out(planes.size());
  for (std::size_t k = 0; k < cols; ++k) {
    std::uint32_t value = 0;
    const unsigned char* col = planes.data() + k * rows * 4;
    for (std::size_t i = 0; i < rows; ++i) {
      std::uint32_t d = 0;
      for (std::size_t b = 0; b < 4; ++b) d |= static_cast<std::uint32_t>(col[b * rows + i]) << (8 * b);
      value += d;
      for (std::size_t b = 0; b < 4; ++b) out[4 * (k * rows + i) + b] = static_cast<unsigned char>((value >> (8 * b)) & 0xffu);
    }
  }
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] int col(const std::string& n) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == n) return static_cast<int>(i);
    }
    return -1;
  }
};

Csv ReadCsv(const fs::path& p) {
  Csv c;
  std::istringstream in(Read(p));
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) c.header.push_back(cell);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> r;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) r.push_back(std::strtod(cell.c_str(), nullptr));
    c.rows.push_back(r);
  }
  return c;
}

std::size_t Count(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

json PageData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"spot-replay-data\">";
  const std::size_t a = html.find(open);
  const std::size_t b = html.find("</script>", a);
  EXPECT_NE(a, std::string::npos);
  EXPECT_NE(b, std::string::npos);
  return json::parse(html.substr(a + open.size(), b - a - open.size()));
}

TEST(Replay, InlinesEveryLoggedValueAsFloat32) {
  spot_view::ReplayResult r;
  const std::string html = spot_view::BuildReplayHtml(kRun.string(), {}, &r);
  const Csv csv = ReadCsv(kRun / "sim.csv");
  ASSERT_GT(csv.rows.size(), 10u);
  EXPECT_EQ(r.log_rows, csv.rows.size());
  EXPECT_TRUE(r.has_reference);
  EXPECT_TRUE(r.has_com);
  EXPECT_TRUE(r.has_plan);
  EXPECT_DOUBLE_EQ(r.t0, csv.rows.front()[0]);
  EXPECT_DOUBLE_EQ(r.t1, csv.rows.back()[0]);
  const json data = PageData(html);
  EXPECT_EQ(data["format"], "spot_view replay 3");
  EXPECT_EQ(data["log"]["layout"], "column-major");
  EXPECT_EQ(data["log"]["encoding"], "u32-delta-planes-deflate");
  EXPECT_EQ(data["log"]["rows"], csv.rows.size());
  const auto columns = data["log"]["columns"].get<std::vector<std::string>>();
  EXPECT_EQ(columns.size(), r.log_columns);
  const std::string open = "<script type=\"text/plain\" id=\"spot-replay-log\">";
  const std::size_t a = html.find(open) + open.size();
  const std::vector<unsigned char> bytes =
      InflateLog(DecodeBase64(html.substr(a, html.find("</script>", a) - a)), csv.rows.size(), columns.size());
  ASSERT_EQ(bytes.size(), csv.rows.size() * columns.size() * 4);
  std::size_t compared = 0;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const int c = csv.col(columns[k]);
    ASSERT_GE(c, 0) << columns[k];
    for (std::size_t i = 0; i < csv.rows.size(); ++i) {
      float f;
      std::memcpy(&f, &bytes[4 * (k * csv.rows.size() + i)], 4);  // column-major, little endian as x86
      const double want = csv.rows[i][static_cast<std::size_t>(c)];
      if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(f)) << columns[k] << " row " << i;
      } else {
        EXPECT_EQ(f, static_cast<float>(want)) << columns[k] << " row " << i;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, csv.rows.size() * columns.size());
  // The summary's outcome and the terrain as the files say.
  const json summary = json::parse(Read(kRun / "summary.json"));
  EXPECT_EQ(data["summary"]["status"], summary["status"]);
  EXPECT_EQ(data["summary"]["fall_time"], summary["fall_time"]);
  EXPECT_EQ(data["summary"]["failure_reason"], summary["failure_reason"]);
  EXPECT_EQ(data["summary"]["footholds"].size(), summary["footholds"].size());
  EXPECT_EQ(data["terrain"]["stones"].size(), json::parse(Read(kRun / "terrain.json"))["stones"].size());
  EXPECT_EQ(data["plan"]["steps"].size(), json::parse(Read(kRun / "plan.json"))["steps"].size());
  EXPECT_EQ(data["joint_names"].size(), 12u);
  EXPECT_NE(data["urdf"].get<std::string>().find("<robot"), std::string::npos);
}

TEST(Replay, PageLoadsNothingAndItsDataCannotCloseTheScript) {
  const fs::path d = CopyRun("hostile_title");
  spot_view::ReplayOptions o;
  o.title = "</script><script>alert(1)</script><!-- & \"x\"";
  const std::string html = spot_view::BuildReplayHtml(d.string(), o);
  // Three script elements (data, log, bundle), each closed once; the URDF's and the title's '<' are
  // escaped inside the JSON, the title is escaped in <title>.
  EXPECT_EQ(Count(html, "<script"), 3u);
  EXPECT_EQ(Count(html, "</script"), 3u);
  EXPECT_EQ(Count(html, "<!--"), 0u);
  EXPECT_NE(html.find("default-src 'none'"), std::string::npos);
  // No address in the page but XML namespace names (three.js creates elements in
  // "http://www.w3.org/1999/xhtml"; a namespace is a name, never fetched).
  for (const std::string scheme : {"http://", "https://"}) {
    for (std::size_t p = html.find(scheme); p != std::string::npos; p = html.find(scheme, p + 1)) {
      const std::string ns = scheme + "www.w3.org/";
      EXPECT_EQ(html.compare(p, ns.size(), ns), 0) << html.substr(p, 80);
    }
  }
  EXPECT_EQ(PageData(html)["title"], o.title);
}

void ExpectError(const fs::path& dir, const std::string& file, const std::string& field, const std::string& text) {
  try {
    (void)spot_view::WriteReplay(dir.string());
    ADD_FAILURE() << "no error, expected " << file << ": " << field;
  } catch (const spot_view::ReplayInputError& e) {
    EXPECT_EQ(fs::path(e.file()).filename().string(), file) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "replay.html")) << "written despite the error";
}

std::string ReplaceOnce(std::string s, const std::string& a, const std::string& b) {
  const std::size_t p = s.find(a);
  EXPECT_NE(p, std::string::npos) << a;
  if (p != std::string::npos) s.replace(p, a.size(), b);
  return s;
}

TEST(Replay, MalformedRunFolderNamesFileAndField) {
  ExpectError(fs::path(SPOT_VIEW_TEST_OUT) / "no_such_run", "no_such_run", "", "not a folder");
  {
    const fs::path d = CopyRun("missing_summary");
    fs::remove(d / "summary.json");
    ExpectError(d, "summary.json", "", "missing");
  }
  const std::string csv = Read(kRun / "sim.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  {
    const fs::path d = CopyRun("csv_missing_column");
    Write(d / "sim.csv", ReplaceOnce(csv, ",tau_rear_left_knee,", ",tau_rear_left_kneeX,"));
    ExpectError(d, "sim.csv", "header", "missing column \"tau_rear_left_knee\"");
  }
  {
    // line 4 (the third data row): its second cell (x) is not a number
    const fs::path d = CopyRun("csv_bad_number");
    std::istringstream in(csv);
    std::string out, line;
    for (int i = 1; std::getline(in, line); ++i) {
      if (i == 4) {
        const std::size_t a = line.find(',') + 1, b = line.find(',', a);
        line = line.substr(0, a) + "1.2.3" + line.substr(b);
      }
      out += line + "\n";
    }
    Write(d / "sim.csv", out);
    ExpectError(d, "sim.csv", "line 4, column \"x\"", "not a number: \"1.2.3\"");
  }
  {
    const fs::path d = CopyRun("csv_short_row");
    Write(d / "sim.csv", csv + "0.5,1,2\n");
    const std::size_t lines = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n'));
    ExpectError(d, "sim.csv", "line " + std::to_string(lines + 1), "columns, got 3");
  }
  {
    const fs::path d = CopyRun("csv_time_back");
    const std::string first_row = csv.substr(header.size() + 1, csv.find('\n', header.size() + 1) - header.size());
    Write(d / "sim.csv", csv + first_row);
    ExpectError(d, "sim.csv", "line " + std::to_string(std::count(csv.begin(), csv.end(), '\n') + 1) + ", column \"t\"",
                "times must increase");
  }
  {
    const fs::path d = CopyRun("csv_header_only");
    Write(d / "sim.csv", header + "\n");
    ExpectError(d, "sim.csv", "rows", "fewer than 2 samples");
  }
  const json summary = json::parse(Read(kRun / "summary.json"));
  {
    const fs::path d = CopyRun("summary_status");
    json s = summary;
    s["status"] = "walked";
    Write(d / "summary.json", s.dump());
    ExpectError(d, "summary.json", "/status", "expected \"arrived\", \"fell\" or \"failed\"");
  }
  {
    const fs::path d = CopyRun("summary_fall_time");
    json s = summary;
    s["fall_time"] = nullptr;
    Write(d / "summary.json", s.dump());
    ExpectError(d, "summary.json", "/fall_time", "fall time");
  }
  {
    const fs::path d = CopyRun("summary_not_json");
    Write(d / "summary.json", "{\"status\": ");
    ExpectError(d, "summary.json", "", "invalid JSON");
  }
  {
    const fs::path d = CopyRun("terrain_bad");
    json t = json::parse(Read(kRun / "terrain.json"));
    t["stones"][1]["polygon"] = json::array({json::array({0, 0}), json::array({1, 0})});
    Write(d / "terrain.json", t.dump());
    ExpectError(d, "terrain.json", "/stones/1/polygon", "");
  }
  {
    const fs::path d = CopyRun("plan_bad");
    json p = json::parse(Read(kRun / "plan.json"));
    p["steps"][2]["moved"] = "up";
    Write(d / "plan.json", p.dump());
    ExpectError(d, "plan.json", "/steps/2/moved", "expected null");
  }
}

TEST(Replay, FailureKeepsAnEarlierReplay) {
  const fs::path d = CopyRun("keep_earlier");
  const spot_view::ReplayResult r = spot_view::WriteReplay(d.string());
  EXPECT_EQ(r.path, (d / "replay.html").string());
  const std::string before = Read(d / "replay.html");
  EXPECT_EQ(before.size(), r.bytes);
  Write(d / "summary.json", "[]");
  EXPECT_THROW((void)spot_view::WriteReplay(d.string()), spot_view::ReplayInputError);
  EXPECT_EQ(Read(d / "replay.html"), before);
}

TEST(Replay, WithoutPlanOrOptionalColumns) {
  // spot_sim's runs have no plan.json; an older log has no ref_*/com_* columns.
  const fs::path d = CopyRun("no_plan_old_log");
  fs::remove(d / "plan.json");
  const Csv csv = ReadCsv(kRun / "sim.csv");
  const int ref = csv.col("ref_x");
  ASSERT_GT(ref, 0);
  std::string out;
  std::istringstream in(Read(kRun / "sim.csv"));
  for (std::string line; std::getline(in, line);) {
    // cut every column from ref_x on (ref_*, com_* are the last ones)
    std::size_t p = 0;
    for (int i = 0; i < ref; ++i) p = line.find(',', p) + 1;
    out += line.substr(0, p - 1) + "\n";
  }
  Write(d / "sim.csv", out);
  spot_view::ReplayResult r;
  const std::string html = spot_view::BuildReplayHtml(d.string(), {}, &r);
  EXPECT_FALSE(r.has_reference);
  EXPECT_FALSE(r.has_com);
  EXPECT_FALSE(r.has_plan);
  EXPECT_EQ(r.log_rows, csv.rows.size());
  EXPECT_TRUE(PageData(html)["plan"].is_null());
}

}  // namespace
