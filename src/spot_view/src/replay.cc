#include "spot_view/replay.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <zlib.h>
#include <spot_io/file.h>
#include <spot_io/json.h>
#include <spot_io/text.h>
#include <spot_kinematics/model.h>
#include <terrain_io/terrain_error.h>
#include <terrain_io/terrain_file.h>

#include "base64.h"

namespace spot_view {

ReplayInputError::ReplayInputError(std::string file, std::string field, const std::string& problem)
    : std::runtime_error(file + ": " + (field.empty() ? std::string() : field + ": ") + problem),
      file_(std::move(file)),
      field_(std::move(field)) {}

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kLegs[4] = {"front_left", "front_right", "rear_left", "rear_right"};

// ---- sim.csv

struct CsvLog {
  std::vector<std::string> columns;  // the inlined ones, in order
  std::vector<float> data;           // rows x columns
  std::size_t rows = 0;
  double t0 = 0.0, t1 = 0.0;
  bool has_reference = false, has_com = false;
};

std::vector<std::string_view> SplitLine(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(line.substr(start));
      return out;
    }
    out.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

CsvLog ParseLog(const std::string& path, const std::string& text,
                const std::array<std::string, 12>& joints) {
  std::vector<std::string> required = {"t", "x", "y", "z", "qw", "qx", "qy", "qz", "roll", "pitch", "yaw"};
  for (const auto& j : joints) required.push_back(j);
  for (const char* l : kLegs) required.push_back(std::string("contact_") + l);
  for (const auto& j : joints) required.push_back("tau_" + j);
  for (const char* l : kLegs) {
    for (const char* a : {"_x", "_y", "_z"}) required.push_back(std::string("foot_") + l + a);
  }
  for (const char* l : kLegs) {
    for (const char* a : {"_x", "_y", "_z"}) required.push_back(std::string("force_") + l + a);
  }
  std::vector<std::string> reference = {"ref_x", "ref_y", "ref_z", "ref_qw", "ref_qx", "ref_qy", "ref_qz"};
  for (const auto& j : joints) reference.push_back("ref_" + j);
  const std::vector<std::string> com = {"com_x", "com_y", "com_z"};

  std::string_view all(text);
  const std::size_t eol = all.find('\n');
  if (all.empty() || eol == std::string_view::npos) {
    throw ReplayInputError(path, "line 1", "no header line (an empty or truncated log)");
  }
  std::string_view header = all.substr(0, eol);
  if (!header.empty() && header.back() == '\r') header.remove_suffix(1);
  const std::vector<std::string_view> names = SplitLine(header);
  auto find = [&](const std::string& name) -> int {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return static_cast<int>(i);
    }
    return -1;
  };
  CsvLog log;
  std::vector<int> source;     // CSV column of each inlined column
  std::vector<bool> finite;    // must be finite
  for (const auto& n : required) {
    const int c = find(n);
    if (c < 0) throw ReplayInputError(path, "header", "missing column \"" + n + "\"");
    log.columns.push_back(n);
    source.push_back(c);
    finite.push_back(true);
  }
  auto optional = [&](const std::vector<std::string>& group, bool must_be_finite) {
    for (const auto& n : group) {
      if (find(n) < 0) return false;
    }
    for (const auto& n : group) {
      log.columns.push_back(n);
      source.push_back(find(n));
      finite.push_back(must_be_finite);
    }
    return true;
  };
  log.has_reference = optional(reference, false);  // NaN: no reference base at that time
  log.has_com = optional(com, true);

  const std::size_t width = log.columns.size();
  std::size_t pos = eol + 1;
  std::size_t line_no = 1;
  double last_t = -INFINITY;
  std::vector<double> row(names.size());
  while (pos < all.size()) {
    std::size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) end = all.size();
    std::string_view line = all.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    const std::vector<std::string_view> cells = SplitLine(line);
    const std::string where = "line " + std::to_string(line_no);
    if (cells.size() != names.size()) {
      throw ReplayInputError(path, where, "expected " + std::to_string(names.size()) + " columns, got " +
                                              std::to_string(cells.size()));
    }
    for (std::size_t k = 0; k < width; ++k) {
      const std::string cell(cells[static_cast<std::size_t>(source[k])]);
      char* stop = nullptr;
      errno = 0;
      const double v = std::strtod(cell.c_str(), &stop);
      if (cell.empty() || stop != cell.c_str() + cell.size()) {
        throw ReplayInputError(path, where + ", column \"" + log.columns[k] + "\"",
                               "not a number: \"" + spot_io::Printable(cell, 40) + "\"");
      }
      if (finite[k] && !std::isfinite(v)) {
        throw ReplayInputError(path, where + ", column \"" + log.columns[k] + "\"", "not finite");
      }
      if (std::isfinite(v) && std::abs(v) > 3.0e38) {
        throw ReplayInputError(path, where + ", column \"" + log.columns[k] + "\"", "out of range");
      }
      row[k] = v;
    }
    if (!(row[0] > last_t)) {
      throw ReplayInputError(path, where + ", column \"t\"", "times must increase");
    }
    last_t = row[0];
    for (std::size_t k = 0; k < width; ++k) log.data.push_back(static_cast<float>(row[k]));
    if (log.rows == 0) log.t0 = row[0];
    log.t1 = row[0];
    ++log.rows;
  }
  if (log.rows < 2) throw ReplayInputError(path, "rows", "fewer than 2 samples");
  return log;
}

// The log's float32 values column after column (little endian): the page reads a column as
// one contiguous view, with no copy and no pass over the rows.
// The log's encoding "u32-delta-planes-deflate" (lossless: the float32 values bit for bit): per
// column, each row's float32 bit pattern as a uint32 minus the previous row's (mod 2^32, the
// first row minus 0), the column's 4 x rows bytes stored as 4 planes (the lowest byte of
// every row, then the next, ...), the columns one after the other; all of it zlib-compressed
// (RFC 1950, the browser's DecompressionStream("deflate")), then base64. Smooth 100 Hz series
// have small differences, so the upper planes are runs of 0x00 / 0xff: 2.04 MB of float32 of a
// 60 s run deflate to 0.90 MB (the plain float32 to 1.48 MB).
std::string ColumnsBase64(const CsvLog& log) {
  const std::size_t width = log.columns.size(), n = log.rows;
  std::string bytes(width * n * 4, '\0');
  for (std::size_t k = 0; k < width; ++k) {
    std::uint32_t prev = 0;
    char* col = bytes.data() + k * n * 4;
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t u;
      std::memcpy(&u, &log.data[i * width + k], 4);
      const std::uint32_t d = u - prev;
      prev = u;
      for (std::size_t b = 0; b < 4; ++b) col[b * n + i] = static_cast<char>((d >> (8 * b)) & 0xffu);
    }
  }
  uLongf size = compressBound(static_cast<uLong>(bytes.size()));
  std::string z(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(bytes.data()),
                static_cast<uLong>(bytes.size()), Z_DEFAULT_COMPRESSION) != Z_OK) {
    throw std::runtime_error("spot_view: zlib could not compress the log");
  }
  z.resize(size);
  return Base64Encode(z);
}

// ---- JSON checks

struct Doc {
  std::string file;
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw ReplayInputError(file, field, what);
  }
  const json& at(const json& j, const char* key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) fail(where + "/" + key, "missing");
    return j[key];
  }
  double number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, "expected a number, got " + spot_io::Printable(j.dump(), 40));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, "not finite");
    return v;
  }
  json OptNumber(const json& j, const char* key, const std::string& where) const {
    if (!j.contains(key) || j[key].is_null()) return nullptr;
    return number(j[key], where + "/" + key);
  }
  json vec(const json& j, std::size_t n, const std::string& where) const {
    if (!j.is_array() || j.size() != n) fail(where, "expected an array of " + std::to_string(n) + " numbers");
    json out = json::array();
    for (std::size_t i = 0; i < n; ++i) out.push_back(number(j[i], where + "/" + std::to_string(i)));
    return out;
  }
  std::string string(const json& j, const std::string& where) const {
    if (!j.is_string()) fail(where, "expected a string");
    return j.get<std::string>();
  }
};

json SummaryData(const std::string& path) {
  const Doc d{path};
  json j;
  try {
    j = spot_io::ReadJsonFile(path, "run summary");
  } catch (const spot_io::IoError& e) {
    throw ReplayInputError(path, "", e.problem());
  }
  if (!j.is_object()) d.fail("", "expected an object");
  json out;
  const std::string status = d.string(d.at(j, "status", ""), "/status");
  if (status != "arrived" && status != "fell" && status != "failed") {
    d.fail("/status", "expected \"arrived\", \"fell\" or \"failed\", got \"" + spot_io::Printable(status, 40) + "\"");
  }
  out["status"] = status;
  out["fall_time"] = d.OptNumber(j, "fall_time", "");
  out["failure_time"] = d.OptNumber(j, "failure_time", "");
  if (status == "fell" && out["fall_time"].is_null()) d.fail("/fall_time", "a fallen run needs its fall time");
  out["failure_reason"] = nullptr;
  if (j.contains("failure_reason") && !j["failure_reason"].is_null()) {
    out["failure_reason"] = d.string(j["failure_reason"], "/failure_reason");
  }
  out["torque_limit_ratio"] = j.contains("torque_limit_ratio") ? d.number(j["torque_limit_ratio"], "/torque_limit_ratio") : 0.98;
  const json& fh = d.at(j, "footholds", "");
  if (!fh.is_array()) d.fail("/footholds", "expected an array");
  json footholds = json::array();
  for (std::size_t i = 0; i < fh.size(); ++i) {
    const std::string w = "/footholds/" + std::to_string(i);
    const json& f = fh[i];
    const std::string leg = d.string(d.at(f, "leg", w), w + "/leg");
    if (std::none_of(std::begin(kLegs), std::end(kLegs), [&](const char* l) { return leg == l; })) {
      d.fail(w + "/leg", "unknown leg \"" + spot_io::Printable(leg, 40) + "\"");
    }
    footholds.push_back({{"leg", leg},
                         {"planned_time", d.number(d.at(f, "planned_time", w), w + "/planned_time")},
                         {"measured_time", d.number(d.at(f, "measured_time", w), w + "/measured_time")},
                         {"touchdown_time", d.OptNumber(f, "touchdown_time", w)},
                         {"planned", d.vec(d.at(f, "planned", w), 3, w + "/planned")},
                         {"actual", d.vec(d.at(f, "actual", w), 3, w + "/actual")},
                         {"error", d.number(d.at(f, "error", w), w + "/error")}});
  }
  out["footholds"] = footholds;
  const json& world = d.at(d.at(j, "options", ""), "world", "/options");
  out["pit_floor_z"] = d.number(d.at(world, "pit_floor_z", "/options/world"), "/options/world/pit_floor_z");
  for (const char* k : {"forward_speed", "max_landing_error", "max_torque_ratio", "torque_limit_fraction"}) {
    if (j.contains(k) && j[k].is_number()) out[k] = j[k];
  }
  return out;
}

json PlanData(const std::string& path) {
  const Doc d{path};
  json j;
  try {
    j = spot_io::ReadJsonFile(path, "plan");
  } catch (const spot_io::IoError& e) {
    throw ReplayInputError(path, "", e.problem());
  }
  const json& steps = d.at(j, "steps", "");
  if (!steps.is_array() || steps.empty()) d.fail("/steps", "expected a non-empty array");
  json out = json::array();
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string w = "/steps/" + std::to_string(i);
    const json& s = steps[i];
    json st = {{"left", d.vec(d.at(s, "left", w), 2, w + "/left")},
               {"right", d.vec(d.at(s, "right", w), 2, w + "/right")},
               {"left_z", s.contains("left_z") ? d.number(s["left_z"], w + "/left_z") : 0.0},
               {"right_z", s.contains("right_z") ? d.number(s["right_z"], w + "/right_z") : 0.0},
               {"moved", nullptr}};
    if (s.contains("moved") && !s["moved"].is_null()) {
      const std::string m = d.string(s["moved"], w + "/moved");
      if (m != "left" && m != "right") d.fail(w + "/moved", "expected null, \"left\" or \"right\"");
      st["moved"] = m;
    }
    out.push_back(st);
  }
  return {{"steps", out}};
}

json TerrainData(const std::string& path) {
  terrain_io::Terrain t;
  try {
    t = terrain_io::LoadTerrainFile(path);
  } catch (const terrain_io::TerrainError& e) {
    throw ReplayInputError(path, e.json_path(), e.problem());
  }
  json stones = json::array();
  for (const auto& s : t.stones) {
    json poly = json::array();
    for (const auto& v : s.vertices()) poly.push_back({v.x(), v.y()});
    stones.push_back({{"name", s.name()}, {"polygon", poly}, {"z", s.z()}});
  }
  json goal = json::array();
  for (const auto& v : t.goal) goal.push_back({v.x(), v.y()});
  return {{"stones", stones},
          {"start", {{"left", {t.start.left.x(), t.start.left.y()}}, {"right", {t.start.right.x(), t.start.right.y()}}}},
          {"goal", goal}};
}

// JSON inside <script type="application/json">: no "<" at all ("</script>" and "<!--" would
// end or change the element); "<" appears only inside JSON strings, where \u003c is the same.
std::string ScriptSafeJson(const json& j) {
  const std::string s = j.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(s.size() + s.size() / 50);
  for (char c : s) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

bool ContainsNoCase(const std::string& hay, const std::string& needle) {
  auto it = std::search(hay.begin(), hay.end(), needle.begin(), needle.end(),
                        [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == b; });
  return it != hay.end();
}

}  // namespace

std::string DefaultBundlePath() {
  const std::string installed = SPOT_VIEW_INSTALL_BUNDLE;
  std::error_code ec;
  if (fs::exists(installed, ec)) return installed;
  return SPOT_VIEW_BUILD_BUNDLE;
}

std::string BuildReplayHtml(const std::string& run_dir, const ReplayOptions& options, ReplayResult* result) {
  std::error_code ec;
  if (run_dir.empty()) throw ReplayInputError("<run folder>", "", "empty path");
  if (!fs::is_directory(run_dir, ec)) throw ReplayInputError(run_dir, "", "not a folder (a run folder is expected)");
  const fs::path dir(run_dir);
  auto require = [&](const char* name) {
    const fs::path p = dir / name;
    if (!fs::exists(p, ec)) throw ReplayInputError(p.string(), "", "missing (every run folder has it)");
    return p.string();
  };
  const std::string csv_path = require("sim.csv");
  const std::string summary_path = require("summary.json");
  const std::string terrain_path = require("terrain.json");

  const std::string urdf_path = options.urdf_path.empty() ? spot_kinematics::DefaultUrdfPath() : options.urdf_path;
  const std::string urdf = spot_io::ReadFile(urdf_path, "URDF", std::size_t{16} << 20);
  spot_kinematics::Model model;
  try {
    model = spot_kinematics::ParseModel(urdf);
  } catch (const spot_kinematics::UrdfError& e) {
    throw ReplayInputError(urdf_path, "", e.what());
  }
  const std::string bundle_path = options.bundle_path.empty() ? DefaultBundlePath() : options.bundle_path;
  const std::string bundle = spot_io::ReadFile(bundle_path, "viewer bundle", std::size_t{64} << 20);
  if (ContainsNoCase(bundle, "</script") || ContainsNoCase(bundle, "<!--")) {
    throw spot_io::IoError(bundle_path, "the bundle contains \"</script\" or \"<!--\" and cannot be inlined");
  }

  std::string csv;
  try {
    csv = spot_io::ReadFile(csv_path, "simulation log", options.max_log_bytes);
  } catch (const spot_io::IoError& e) {
    throw ReplayInputError(csv_path, "", e.problem());
  }
  CsvLog log = ParseLog(csv_path, csv, model.joint_names);
  csv.clear();
  csv.shrink_to_fit();

  json data;
  data["format"] = "spot_view replay 3";
  const std::string title = options.title.empty() ? "Spot replay: " + fs::absolute(dir, ec).lexically_normal().string() : options.title;
  data["title"] = title;
  data["urdf"] = urdf;
  data["joint_names"] = model.joint_names;
  data["terrain"] = TerrainData(terrain_path);
  json summary = SummaryData(summary_path);
  data["pit_floor_z"] = summary["pit_floor_z"];
  data["summary"] = summary;
  const fs::path plan_path = dir / "plan.json";
  data["plan"] = fs::exists(plan_path, ec) ? PlanData(plan_path.string()) : json(nullptr);
  // the values: #spot-replay-log, column-major
  data["log"] = {{"rows", log.rows}, {"columns", log.columns}, {"layout", "column-major"},
                 {"encoding", "u32-delta-planes-deflate"}};

  std::string html;
  html.reserve(bundle.size() + log.data.size() * 6 + urdf.size() * 2 + 4096);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  // Nothing is ever loaded: no connection, no frame, no font; only this page's own script and
  // style (and the canvas textures it draws).
  html += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
          "style-src 'unsafe-inline'; img-src data: blob:\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + spot_io::EscapeXml(title) + "</title>\n</head>\n<body>\n";
  html += "<noscript>This replay needs JavaScript (and WebGL).</noscript>\n";
  html += "<script type=\"application/json\" id=\"spot-replay-data\">";
  html += ScriptSafeJson(data);
  html += "</script>\n<script>\n";
  // The bundle before the log: it builds the scene and starts the GPU's pipeline compiles from
  // the small JSON above while the browser still reads and parses the log below (it reads
  // the log once the document is parsed).
  html += bundle;
  html += "\n</script>\n";
  // The log's float32 values (column after column, ColumnsBase64's encoding) as base64: its own
  // element, so that the page parses the small JSON above without scanning megabytes of it.
  html += "<script type=\"text/plain\" id=\"spot-replay-log\">";
  html += ColumnsBase64(log);
  html += "</script>\n</body>\n</html>\n";
  if (result) {
    result->path = (dir / "replay.html").string();
    result->bytes = html.size();
    result->log_rows = log.rows;
    result->log_columns = log.columns.size();
    result->t0 = log.t0;
    result->t1 = log.t1;
    result->has_reference = log.has_reference;
    result->has_com = log.has_com;
    result->has_plan = !data["plan"].is_null();
  }
  return html;
}

ReplayResult WriteReplay(const std::string& run_dir, const ReplayOptions& options) {
  ReplayResult r;
  const std::string html = BuildReplayHtml(run_dir, options, &r);
  spot_io::WriteFileAtomically(r.path, html);
  return r;
}

}  // namespace spot_view
