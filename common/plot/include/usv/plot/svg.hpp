#pragma once
// A small SVG writer: the document, its elements with escaped text, and the units. Sizes
// are in points (1/72 inch) so that figures come out at print size: a paper column is
// about 88 mm (250 pt) wide.

#include <sstream>
#include <string>
#include <vector>

#include "usv/geometry/vec2.hpp"

namespace usv::plot {

inline constexpr double kPointsPerMm = 72.0 / 25.4;

/// How a shape is drawn. Empty strings leave the SVG default out.
struct Style {
  std::string stroke = "none";
  double stroke_width = 1.0;
  std::string fill = "none";
  double fill_opacity = 1.0;
  double stroke_opacity = 1.0;
  std::string dash;  ///< stroke-dasharray, e.g. "3 2"
  bool round_joins = false;
};

/// A stroke only.
Style lineStyle(const std::string& colour, double width_pt, const std::string& dash = "");
/// A filled area with an optional edge.
Style areaStyle(const std::string& fill, const std::string& edge = "none", double edge_width_pt = 0.0,
                const std::string& dash = "");

enum class Anchor { kStart, kMiddle, kEnd };

struct TextStyle {
  double size_pt = 8.0;
  Anchor anchor = Anchor::kStart;
  std::string colour = "#000";
  bool bold = false;
  double rotate_deg = 0.0;  ///< about the text's anchor point
};

/// Escapes &, <, >, " and ' for SVG text and attribute values.
std::string escapeXml(const std::string& text);

/// A coordinate as written into the SVG (to 0.01 pt), for building path data.
std::string svgNumber(double v);

class Svg {
 public:
  Svg(double width_pt, double height_pt);

  double width() const { return width_; }
  double height() const { return height_; }

  /// <g id="..." class="...">; either may be empty. `clip_id` / `mask_id` name a clipPath /
  /// mask defined before (beginClipPath, beginMask); empty: none.
  void beginGroup(const std::string& id, const std::string& css_class = "", const std::string& clip_id = "",
                  const std::string& mask_id = "");
  void endGroup();
  /// <clipPath id="...">: the shapes drawn until endGroup() are the clip region.
  void beginClipPath(const std::string& id);
  /// <mask id="..."> over the page rectangle (x, y, w, h): the shapes drawn until
  /// endGroup() set what shows through (white: shown, black: hidden).
  void beginMask(const std::string& id, double x, double y, double w, double h);

  void rect(double x, double y, double w, double h, const Style& style, const std::string& id = "");
  void line(double x1, double y1, double x2, double y2, const Style& style);
  void polyline(const std::vector<geom::Vec2>& points, const Style& style, const std::string& id = "",
                const std::string& css_class = "");
  void polygon(const std::vector<geom::Vec2>& points, const Style& style, const std::string& css_class = "");
  void circle(double cx, double cy, double r, const Style& style, const std::string& css_class = "");
  /// A <path> with the path data `d` (built with the same coordinates as the rest).
  void path(const std::string& d, const Style& style, const std::string& css_class = "",
            const std::string& mask_id = "");
  void text(double x, double y, const std::string& content, const TextStyle& style, const std::string& css_class = "");
  /// A <title> for the element just opened (tooltips; names a group for readers).
  void title(const std::string& content);

  /// The whole document. Every group must be closed.
  std::string str() const;

 private:
  static std::string styleAttributes(const Style& style);
  double width_;
  double height_;
  std::vector<std::string> closers_;  ///< end tags of the open groups, clip paths, masks
  std::ostringstream body_;
};

}  // namespace usv::plot
