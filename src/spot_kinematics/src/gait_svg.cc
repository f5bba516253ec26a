// SVG picture of a gait: an overview and one panel per stance.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "spot_io/text.h"
#include "spot_kinematics/gait.h"

namespace spot_kinematics {
namespace {

constexpr std::array<const char*, kNumLegs> kLegColour = {"#d03030", "#3050d0", "#e08a00",
                                                          "#7a3cb0"};

/// Body outline: the rectangle through the four hips' leg planes (hip_x origin x, hip_x origin y
/// + the leg-plane offset l1), from the model.
std::array<Eigen::Vector2d, 4> BodyOutline(const Model& model, const BodyPose& body) {
  std::array<Eigen::Vector2d, 4> out;
  const Eigen::Rotation2Dd R(body.yaw);
  const std::array<Leg, 4> order = {Leg::kFrontLeft, Leg::kFrontRight, Leg::kRearRight,
                                    Leg::kRearLeft};
  for (int i = 0; i < 4; ++i) {
    const LegGeometry& g = model.leg(order[i]);
    const Eigen::Vector2d corner(g.hip_x_origin.x(), g.hip_x_origin.y() + g.l1);
    out[i] = body.xyz.head<2>() + R * corner;
  }
  return out;
}

struct Box {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  void add(const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

class Writer {
 public:
  Writer() {
    s_.setf(std::ios::fixed);
    s_.precision(4);
  }
  std::ostringstream& out() { return s_; }
  void polygon(const std::vector<Eigen::Vector2d>& pts, const char* fill, const char* stroke,
               double width, const char* extra = "") {
    s_ << "<polygon points=\"";
    for (const auto& p : pts) s_ << p.x() << "," << p.y() << " ";
    s_ << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"" << width
       << "\" " << extra << "/>\n";
  }
  void circle(const Eigen::Vector2d& c, double r, const char* fill, const char* stroke,
              double width) {
    s_ << "<circle cx=\"" << c.x() << "\" cy=\"" << c.y() << "\" r=\"" << r << "\" fill=\"" << fill
       << "\" stroke=\"" << stroke << "\" stroke-width=\"" << width << "\"/>\n";
  }
  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const char* stroke, double width,
            const char* extra = "") {
    s_ << "<line x1=\"" << a.x() << "\" y1=\"" << a.y() << "\" x2=\"" << b.x() << "\" y2=\""
       << b.y() << "\" stroke=\"" << stroke << "\" stroke-width=\"" << width << "\" " << extra
       << "/>\n";
  }
  /// A nested <svg> showing the world box [lo, hi] (y up) at pixel (x, y), `scale` px per m.
  void BeginView(double x, double y, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                 double scale) {
    const Eigen::Vector2d size = hi - lo;
    s_ << "<svg x=\"" << x << "\" y=\"" << y << "\" width=\"" << size.x() * scale
       << "\" height=\"" << size.y() * scale << "\" viewBox=\"" << lo.x() << " " << -hi.y()
       << " " << size.x() << " " << size.y() << "\">\n<g transform=\"scale(1,-1)\">\n";
  }
  void EndView() { s_ << "</g>\n</svg>\n"; }
  void text(double x, double y, const std::string& t, int size = 11) {
    s_ << "<text x=\"" << x << "\" y=\"" << y << "\" font-size=\"" << size << "\">"
       << spot_io::EscapeXml(t) << "</text>\n";
  }

 private:
  std::ostringstream s_;
};

void DrawStones(Writer& w, const Terrain& terrain, double width) {
  for (const Stone& st : terrain.stones) w.polygon(st.polygon, "#e4e0d8", "#9a9080", width);
}

std::vector<Eigen::Vector2d> ToVector(const std::array<Eigen::Vector2d, 4>& a) {
  return {a.begin(), a.end()};
}

}  // namespace

std::string GaitToSvg(const Model& model, const GaitResult& gait, const Terrain& terrain) {
  Writer w;
  // Overview box: stones, feet and bodies.
  Box box;
  for (const Stone& st : terrain.stones) {
    for (const auto& p : st.polygon) box.add(p);
  }
  for (const Stance& s : gait.stances) {
    for (const auto& f : s.feet) box.add(f.head<2>());
    for (const auto& c : BodyOutline(model, s.body)) box.add(c);
  }
  if (gait.stances.empty() && terrain.stones.empty()) box.add(Eigen::Vector2d::Zero());
  box.lo -= Eigen::Vector2d::Constant(0.1);
  box.hi += Eigen::Vector2d::Constant(0.1);
  const double overview_scale = std::min(250.0, 1400.0 / std::max(box.hi.x() - box.lo.x(), 0.1));
  const double ov_w = (box.hi.x() - box.lo.x()) * overview_scale;
  const double ov_h = (box.hi.y() - box.lo.y()) * overview_scale;

  // Panels: a 1.6 m x 1.1 m window around each stance's body.
  const Eigen::Vector2d half(0.8, 0.55);
  const double panel_scale = 140.0, gap = 8.0, label = 16.0;
  const double pw = 2 * half.x() * panel_scale, ph = 2 * half.y() * panel_scale;
  const int cols = 6;
  const int rows = static_cast<int>((gait.stances.size() + cols - 1) / cols);
  const double width = std::max(ov_w, cols * (pw + gap)) + 2 * gap;
  const double top = 24 + ov_h + 2 * gap;
  const double height = top + rows * (ph + label + gap) + gap;

  auto& s = w.out();
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  std::ostringstream title;
  title << "spot_gait: " << gait.stances.size() << " stances, " << gait.hind_steps_skipped
        << " hind steps skipped, " << gait.catch_up_steps << " catch-up steps"
        << (gait.is_success() ? "" : " - FAILED: " + gait.message)
        << "  (feet: front_left red, front_right blue, rear_left orange, rear_right purple;"
        << " support triangle yellow, CoM black)";
  w.text(gap, 16, title.str(), 12);

  // Overview: stones, the body path, every foothold.
  w.BeginView(gap, 24, box.lo, box.hi, overview_scale);
  DrawStones(w, terrain, 0.004);
  s << "<polyline fill=\"none\" stroke=\"#404040\" stroke-width=\"0.006\" points=\"";
  for (const Stance& st : gait.stances) s << st.body.xyz.x() << "," << st.body.xyz.y() << " ";
  s << "\"/>\n";
  for (const Stance& st : gait.stances) {
    for (int l = 0; l < kNumLegs; ++l) {
      w.circle(st.feet[l].head<2>(), model.foot_radius, "none", kLegColour[l], 0.006);
    }
  }
  w.EndView();

  for (std::size_t k = 0; k < gait.stances.size(); ++k) {
    const Stance& st = gait.stances[k];
    const int r = static_cast<int>(k) / cols, c = static_cast<int>(k) % cols;
    const double x = gap + c * (pw + gap), y = top + r * (ph + label + gap);
    std::ostringstream lab;
    lab << k << ": " << (st.swing ? std::string(LegName(*st.swing)) : std::string("start"))
        << (st.body_adjusted ? " (body searched)" : "");
    w.text(x, y + 12, lab.str());
    const Eigen::Vector2d centre = st.body.xyz.head<2>();
    w.BeginView(x, y + label, centre - half, centre + half, panel_scale);
    s << "<rect x=\"" << (centre - half).x() << "\" y=\"" << (centre - half).y() << "\" width=\""
      << 2 * half.x() << "\" height=\"" << 2 * half.y()
      << "\" fill=\"#fbfbfb\" stroke=\"#c0c0c0\" stroke-width=\"0.008\"/>\n";
    DrawStones(w, terrain, 0.004);
    if (st.swing && st.support) {
      std::vector<Eigen::Vector2d> tri;
      for (Leg leg : kAllLegs) {
        if (leg != *st.swing) tri.push_back(st.feet[LegIndex(leg)].head<2>());
      }
      w.polygon(tri, "#fff2a8", "#c8a800", 0.004);
      w.polygon(ToVector(BodyOutline(model, st.support->body)), "none", "#808080", 0.006,
                "stroke-dasharray=\"0.03,0.02\"");
      w.circle(st.support->com_touchdown.head<2>(), 0.012, "#c8a800", "#000000", 0.003);
      if (k > 0) {
        const Eigen::Vector2d from = gait.stances[k - 1].feet[LegIndex(*st.swing)].head<2>();
        const Eigen::Vector2d to = st.feet[LegIndex(*st.swing)].head<2>();
        w.circle(from, model.foot_radius, "none", kLegColour[LegIndex(*st.swing)], 0.006);
        w.line(from, to, kLegColour[LegIndex(*st.swing)], 0.006);
      }
    }
    w.polygon(ToVector(BodyOutline(model, st.body)), "none", "#202020", 0.008);
    for (int l = 0; l < kNumLegs; ++l) {
      w.circle(st.feet[l].head<2>(), model.foot_radius, kLegColour[l], "#000000", 0.003);
    }
    w.circle(st.com.head<2>(), 0.012, "#000000", "#000000", 0.0);
    w.EndView();
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace spot_kinematics
