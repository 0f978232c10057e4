#include "usv/plot/svg.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace usv::plot {
namespace {

// Coordinates to 0.01 pt: well below what print or screen resolves, and short files.
std::string num(double v) {
  if (!std::isfinite(v)) return "0";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  std::string s = buffer;
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string attribute(const char* name, const std::string& value) {
  return value.empty() ? std::string() : std::string(" ") + name + "=\"" + escapeXml(value) + "\"";
}

std::string pointList(const std::vector<geom::Vec2>& points) {
  std::string out;
  for (const geom::Vec2& p : points) {
    if (!out.empty()) out += ' ';
    out += num(p.x) + "," + num(p.y);
  }
  return out;
}

}  // namespace

std::string svgNumber(double v) { return num(v); }

Style lineStyle(const std::string& colour, double width_pt, const std::string& dash) {
  Style s;
  s.stroke = colour;
  s.stroke_width = width_pt;
  s.dash = dash;
  return s;
}

Style areaStyle(const std::string& fill, const std::string& edge, double edge_width_pt, const std::string& dash) {
  Style s;
  s.fill = fill;
  s.stroke = edge;
  s.stroke_width = edge_width_pt;
  s.dash = dash;
  return s;
}

std::string escapeXml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

Svg::Svg(double width_pt, double height_pt) : width_(width_pt), height_(height_pt) {
  if (!(width_pt > 0.0) || !(height_pt > 0.0)) throw std::invalid_argument("SVG size must be positive");
}

std::string Svg::styleAttributes(const Style& s) {
  std::string out = " stroke=\"" + escapeXml(s.stroke) + "\"";
  if (s.stroke != "none") {
    out += " stroke-width=\"" + num(s.stroke_width) + "\"";
    if (s.stroke_opacity < 1.0) out += " stroke-opacity=\"" + num(s.stroke_opacity) + "\"";
    if (!s.dash.empty()) out += " stroke-dasharray=\"" + escapeXml(s.dash) + "\"";
    if (s.round_joins) out += " stroke-linejoin=\"round\" stroke-linecap=\"round\"";
  }
  out += " fill=\"" + escapeXml(s.fill) + "\"";
  if (s.fill != "none" && s.fill_opacity < 1.0) out += " fill-opacity=\"" + num(s.fill_opacity) + "\"";
  return out;
}

void Svg::beginGroup(const std::string& id, const std::string& css_class, const std::string& clip_id,
                     const std::string& mask_id) {
  body_ << "<g" << attribute("id", id) << attribute("class", css_class)
        << attribute("clip-path", clip_id.empty() ? "" : "url(#" + clip_id + ")")
        << attribute("mask", mask_id.empty() ? "" : "url(#" + mask_id + ")") << ">\n";
  closers_.push_back("</g>");
}

void Svg::beginClipPath(const std::string& id) {
  body_ << "<clipPath" << attribute("id", id) << ">\n";
  closers_.push_back("</clipPath>");
}

void Svg::beginMask(const std::string& id, double x, double y, double w, double h) {
  body_ << "<mask" << attribute("id", id) << " maskUnits=\"userSpaceOnUse\" x=\"" << num(x) << "\" y=\"" << num(y)
        << "\" width=\"" << num(w) << "\" height=\"" << num(h) << "\">\n";
  closers_.push_back("</mask>");
}

void Svg::endGroup() {
  if (closers_.empty()) throw std::logic_error("SVG: endGroup() without beginGroup()");
  body_ << closers_.back() << "\n";
  closers_.pop_back();
}

void Svg::rect(double x, double y, double w, double h, const Style& style, const std::string& id) {
  body_ << "<rect" << attribute("id", id) << " x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w)
        << "\" height=\"" << num(h) << "\"" << styleAttributes(style) << "/>\n";
}

void Svg::line(double x1, double y1, double x2, double y2, const Style& style) {
  body_ << "<line x1=\"" << num(x1) << "\" y1=\"" << num(y1) << "\" x2=\"" << num(x2) << "\" y2=\"" << num(y2) << "\""
        << styleAttributes(style) << "/>\n";
}

void Svg::polyline(const std::vector<geom::Vec2>& points, const Style& style, const std::string& id,
                   const std::string& css_class) {
  body_ << "<polyline" << attribute("id", id) << attribute("class", css_class) << " points=\"" << pointList(points)
        << "\"" << styleAttributes(style) << "/>\n";
}

void Svg::polygon(const std::vector<geom::Vec2>& points, const Style& style, const std::string& css_class) {
  body_ << "<polygon" << attribute("class", css_class) << " points=\"" << pointList(points) << "\""
        << styleAttributes(style) << "/>\n";
}

void Svg::circle(double cx, double cy, double r, const Style& style, const std::string& css_class) {
  body_ << "<circle" << attribute("class", css_class) << " cx=\"" << num(cx) << "\" cy=\"" << num(cy) << "\" r=\""
        << num(r) << "\"" << styleAttributes(style) << "/>\n";
}

void Svg::path(const std::string& d, const Style& style, const std::string& css_class, const std::string& mask_id) {
  body_ << "<path" << attribute("class", css_class) << attribute("mask", mask_id.empty() ? "" : "url(#" + mask_id + ")")
        << " d=\"" << escapeXml(d) << "\"" << styleAttributes(style) << "/>\n";
}

void Svg::text(double x, double y, const std::string& content, const TextStyle& style, const std::string& css_class) {
  static const char* const kAnchors[] = {"start", "middle", "end"};
  body_ << "<text" << attribute("class", css_class) << " x=\"" << num(x) << "\" y=\"" << num(y) << "\" font-size=\""
        << num(style.size_pt) << "\" text-anchor=\"" << kAnchors[static_cast<int>(style.anchor)] << "\" fill=\""
        << escapeXml(style.colour) << "\"";
  if (style.bold) body_ << " font-weight=\"bold\"";
  if (style.rotate_deg != 0.0) {
    body_ << " transform=\"rotate(" << num(style.rotate_deg) << " " << num(x) << " " << num(y) << ")\"";
  }
  body_ << ">" << escapeXml(content) << "</text>\n";
}

void Svg::title(const std::string& content) { body_ << "<title>" << escapeXml(content) << "</title>\n"; }

std::string Svg::str() const {
  if (!closers_.empty()) throw std::logic_error("SVG: a group is still open");
  std::ostringstream out;
  // Width and height in points: the figure's print size; the view box in the same units.
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(width_) << "pt\" height=\""
      << num(height_) << "pt\" viewBox=\"0 0 " << num(width_) << " " << num(height_)
      << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << body_.str() << "</svg>\n";
  return out.str();
}

}  // namespace usv::plot
