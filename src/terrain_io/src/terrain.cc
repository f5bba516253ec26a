#include "terrain_io/terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "convex_polygon.h"
#include "spot_io/text.h"
#include "terrain_io/terrain_error.h"

namespace terrain_io {
namespace {

void CheckFoot(const Terrain& terrain, const Eigen::Vector2d& foot, const std::string& which,
               const std::string& source_name, const std::string& context) {
  const std::string path = "/start/" + which;
  if (!foot.allFinite()) {
    throw TerrainError(source_name, path,
                       which + " foot " + internal::FormatPoint(foot) + " is not finite");
  }
  if (terrain.FindStone(foot) >= 0) return;
  // Say how far the nearest stone is, to make the error actionable.
  double best = std::numeric_limits<double>::infinity();
  std::string nearest;
  for (const Stone& stone : terrain.stones) {
    const double violation = stone.MaxViolation(foot);
    if (violation < best) {
      best = violation;
      nearest = stone.name();
    }
  }
  std::string problem = which + " foot " + internal::FormatPoint(foot) + " is not on any stone";
  if (!context.empty()) problem += " " + context;
  if (!nearest.empty()) {
    problem += " (nearest stone '" + nearest + "' misses it by at least " +
               internal::FormatDouble(best) + " m)";
  }
  throw TerrainError(source_name, path, problem);
}

}  // namespace

std::optional<CenterlineProblem> CheckCenterline(const std::vector<Eigen::Vector2d>& centerline) {
  if (centerline.empty()) return std::nullopt;
  if (centerline.size() < 2) {
    return CenterlineProblem{-1, "a centreline needs at least 2 points, got 1"};
  }
  if (centerline.size() > kMaxCenterlinePoints) {
    return CenterlineProblem{-1, "a centreline may have at most " + std::to_string(kMaxCenterlinePoints) +
                                     " points, got " + std::to_string(centerline.size())};
  }
  for (std::size_t i = 0; i < centerline.size(); ++i) {
    const Eigen::Vector2d& p = centerline[i];
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > kMaxTerrainCoordinate) {
      return CenterlineProblem{static_cast<int>(i), "centreline point " + internal::FormatPoint(p) +
                                                        " is not finite or outside +-" +
                                                        internal::FormatDouble(kMaxTerrainCoordinate) + " m"};
    }
    if (i > 0 && (p - centerline[i - 1]).norm() < 1e-6) {
      return CenterlineProblem{static_cast<int>(i),
                               "centreline point " + internal::FormatPoint(p) +
                                   " repeats the point before it (consecutive points must be at least "
                                   "1e-6 m apart: a segment needs a direction)"};
    }
  }
  return std::nullopt;
}

Eigen::Vector2d CenterlineDirection(const std::vector<Eigen::Vector2d>& centerline,
                                    const Eigen::Vector2d& p) {
  if (centerline.size() < 2) {
    throw std::invalid_argument("CenterlineDirection: a centreline needs at least 2 points, got " +
                                std::to_string(centerline.size()));
  }
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d dir = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i + 1 < centerline.size(); ++i) {
    const Eigen::Vector2d d = centerline[i + 1] - centerline[i];
    const double len2 = d.squaredNorm();
    if (len2 <= 0) continue;
    const double f = std::clamp((p - centerline[i]).dot(d) / len2, 0.0, 1.0);
    const double dist = (centerline[i] + f * d - p).squaredNorm();
    if (dist < best) {
      best = dist;
      dir = d / std::sqrt(len2);
    }
  }
  if (dir.squaredNorm() == 0.0) {
    throw std::invalid_argument("CenterlineDirection: the centreline has no segment of positive length");
  }
  return dir;
}

std::optional<std::string> StoneNameProblem(const std::string& name) {
  if (name.empty()) return "stone name is empty";
  if (name.size() > kMaxStoneNameBytes) {
    return "stone name is " + std::to_string(name.size()) + " bytes long, more than the limit of " +
           std::to_string(kMaxStoneNameBytes);
  }
  for (const char c : name) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
      return "stone name '" + spot_io::Printable(name) + "' contains a control character";
    }
  }
  return std::nullopt;
}

int Terrain::FindStone(const Eigen::Vector2d& p, double tol) const {
  for (std::size_t i = 0; i < stones.size(); ++i) {
    if (stones[i].Contains(p, tol)) return static_cast<int>(i);
  }
  return -1;
}

BoundingBox2d Terrain::BoundingBox() const {
  if (stones.empty()) throw std::invalid_argument("Terrain::BoundingBox(): no stones");
  BoundingBox2d box = stones.front().BoundingBox();
  for (const Stone& stone : stones) {
    const BoundingBox2d b = stone.BoundingBox();
    box.min = box.min.cwiseMin(b.min);
    box.max = box.max.cwiseMax(b.max);
  }
  for (const Eigen::Vector2d& v : goal) {
    box.min = box.min.cwiseMin(v);
    box.max = box.max.cwiseMax(v);
  }
  return box;
}

void ValidateTerrain(const Terrain& terrain, const std::string& source_name) {
  if (terrain.stones.empty()) throw TerrainError(source_name, "/stones", "there are no stones");
  std::map<std::string, std::size_t> first_use;
  for (std::size_t i = 0; i < terrain.stones.size(); ++i) {
    const std::string& name = terrain.stones[i].name();
    const std::string path = "/stones/" + std::to_string(i) + "/name";
    if (const auto problem = StoneNameProblem(name)) throw TerrainError(source_name, path, *problem);
    const auto [it, inserted] = first_use.emplace(name, i);
    if (!inserted) {
      throw TerrainError(source_name, path,
                         "duplicate stone name '" + name + "' (already used by /stones/" +
                             std::to_string(it->second) + ")");
    }
  }
  CheckFoot(terrain, terrain.start.left, "left", source_name, "");
  CheckFoot(terrain, terrain.start.right, "right", source_name, "");
  if (const auto problem = internal::CheckConvexPolygon(terrain.goal)) {
    std::string path = "/goal/polygon";
    if (problem->vertex >= 0) path += "/" + std::to_string(problem->vertex);
    throw TerrainError(source_name, path, "goal " + problem->message);
  }
  if (internal::SignedArea(terrain.goal) < 0) {
    throw TerrainError(source_name, "/goal/polygon",
                       "goal polygon must be counter-clockwise (it is clockwise)");
  }
  if (const auto problem = CheckCenterline(terrain.centerline)) {
    std::string path = "/centerline";
    if (problem->vertex >= 0) path += "/" + std::to_string(problem->vertex);
    throw TerrainError(source_name, path, problem->message);
  }
}

Terrain ShrinkTerrain(const Terrain& terrain, double margin) {
  if (!std::isfinite(margin) || margin < 0) {
    throw std::invalid_argument("ShrinkTerrain(margin = " + internal::FormatDouble(margin) +
                                ") needs a finite margin >= 0");
  }
  Terrain shrunk;
  shrunk.start = terrain.start;
  shrunk.goal = terrain.goal;
  shrunk.centerline = terrain.centerline;
  for (const Stone& stone : terrain.stones) {
    if (std::optional<Stone> s = stone.Shrunk(margin)) shrunk.stones.push_back(std::move(*s));
  }
  const std::string source = "<shrink>";
  const std::string context = "after shrinking the stones by " + internal::FormatDouble(margin) +
                              " m";
  if (shrunk.stones.empty()) {
    throw TerrainError(source, "/stones", "no stone is left " + context);
  }
  CheckFoot(shrunk, shrunk.start.left, "left", source, context);
  CheckFoot(shrunk, shrunk.start.right, "right", source, context);
  return shrunk;
}

}  // namespace terrain_io
