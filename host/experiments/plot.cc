#include "experiments/plot.h"

#include <cairo-svg.h>
#include <cairo.h>
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace beckon::host {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kFontFace = "sans-serif";

// --- cairo plumbing -------------------------------------------------------------------------

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

using DrawFn = std::function<void(cairo_t*)>;

// cairo keeps process-wide font caches (toy font faces hold fontconfig patterns) and
// fontconfig keeps its parsed configuration; LeakSanitizer reports both at exit, which fails
// every sanitizer build that draws text. In such builds, release them when the program ends:
// by then no cairo object of ours is alive (every Render() destroys what it creates).
// FcFini is looked up at run time because libfontconfig is only an indirect dependency (of
// libcairo) and cannot be linked by name. Release builds skip all this.
#if defined(__SANITIZE_ADDRESS__)
void ReleaseFontCaches() {
  cairo_debug_reset_static_data();
  if (void* fc_fini = dlsym(RTLD_DEFAULT, "FcFini"); fc_fini != nullptr) {
    reinterpret_cast<void (*)()>(fc_fini)();
  }
}
#endif

void ReleaseFontCachesAtExit() {
#if defined(__SANITIZE_ADDRESS__)
  static std::once_flag once;
  std::call_once(once, [] { std::atexit(ReleaseFontCaches); });
#endif
}

void CheckCairo(cairo_status_t status, const std::string& what) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cairo: " + what + ": " + cairo_status_to_string(status));
  }
}

// Draws `draw` on a width x height canvas once per requested format.
std::vector<std::string> Render(const std::string& path_stem, double width, double height,
                                double png_scale, const std::vector<ImageFormat>& formats,
                                const DrawFn& draw) {
  if (formats.empty()) throw std::invalid_argument("plot: no output format requested");
  if (!(width > 0.0) || !(height > 0.0) || !std::isfinite(width) || !std::isfinite(height)) {
    throw std::invalid_argument("plot: canvas size must be positive");
  }
  if (!(png_scale > 0.0) || !std::isfinite(png_scale)) {
    throw std::invalid_argument("plot: png_scale must be positive");
  }
  ReleaseFontCachesAtExit();
  std::vector<std::string> written;
  for (const ImageFormat format : formats) {
    if (format == ImageFormat::kPng) {
      const std::string file = path_stem + ".png";
      const int w = static_cast<int>(std::lround(width * png_scale));
      const int h = static_cast<int>(std::lround(height * png_scale));
      SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h));
      CheckCairo(cairo_surface_status(surface.get()), "image surface for " + file);
      {
        ContextPtr cr(cairo_create(surface.get()));
        cairo_scale(cr.get(), png_scale, png_scale);
        draw(cr.get());
        CheckCairo(cairo_status(cr.get()), "drawing " + file);
      }
      CheckCairo(cairo_surface_write_to_png(surface.get(), file.c_str()), "writing " + file);
      written.push_back(file);
    } else {
      const std::string file = path_stem + ".svg";
      SurfacePtr surface(cairo_svg_surface_create(file.c_str(), width, height));
      CheckCairo(cairo_surface_status(surface.get()), "creating " + file);
      {
        ContextPtr cr(cairo_create(surface.get()));
        draw(cr.get());
        CheckCairo(cairo_status(cr.get()), "drawing " + file);
      }
      cairo_surface_finish(surface.get());
      CheckCairo(cairo_surface_status(surface.get()), "writing " + file);
      written.push_back(file);
    }
  }
  return written;
}

void SetColor(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

// Fills the current path in `fill`, then outlines it in `line` (the turtle's body parts).
void FillAndStroke(cairo_t* cr, Rgb fill, Rgb line) {
  SetColor(cr, fill);
  cairo_fill_preserve(cr);
  SetColor(cr, line);
  cairo_stroke(cr);
}

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

void SetFont(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFontFace, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double TextWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  return ext.x_advance;
}

// Draws text with the current font and source, aligned at (x, y), rotated by angle (rad,
// clockwise on screen) around that point. Vertical alignment uses the font's ascent and
// descent so labels of one row share a baseline.
void DrawText(cairo_t* cr, double x, double y, const std::string& text, HAlign h, VAlign v,
              double angle = 0.0) {
  if (text.empty()) return;
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double w = TextWidth(cr, text);
  double dx = 0.0;
  if (h == HAlign::kCenter) dx = -0.5 * w;
  if (h == HAlign::kRight) dx = -w;
  double dy = 0.0;
  switch (v) {
    case VAlign::kTop:
      dy = fe.ascent;
      break;
    case VAlign::kMiddle:
      dy = 0.5 * (fe.ascent - fe.descent);
      break;
    case VAlign::kBaseline:
      dy = 0.0;
      break;
    case VAlign::kBottom:
      dy = -fe.descent;
      break;
  }
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, dx, dy);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

struct Rect {
  double x = 0.0;
  double y = 0.0;
  double w = 0.0;
  double h = 0.0;
  [[nodiscard]] bool Contains(double px, double py) const {
    return px >= x && px <= x + w && py >= y && py <= y + h;
  }
};

// Picks the corner of `area` (inset by `margin`) for a box of size w x h that covers the
// fewest of `points`; ties go to top-right, top-left, bottom-right, bottom-left.
Rect EmptiestCorner(const Rect& area, double w, double h, double margin,
                    const std::vector<std::pair<double, double>>& points) {
  const double left = area.x + margin;
  const double right = area.x + area.w - margin - w;
  const double top = area.y + margin;
  const double bottom = area.y + area.h - margin - h;
  const Rect candidates[4] = {
      {right, top, w, h}, {left, top, w, h}, {right, bottom, w, h}, {left, bottom, w, h}};
  Rect best = candidates[0];
  std::size_t best_count = static_cast<std::size_t>(-1);
  for (const Rect& c : candidates) {
    std::size_t count = 0;
    for (const auto& [px, py] : points) count += c.Contains(px, py) ? 1 : 0;
    if (count < best_count) {
      best_count = count;
      best = c;
    }
  }
  return best;
}

// --- axes -----------------------------------------------------------------------------------

std::string FormatTick(double value, double step) {
  int decimals = 0;
  for (; decimals < 8; ++decimals) {
    const double scaled = step * std::pow(10.0, decimals);
    if (std::fabs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, std::fabs(scaled))) break;
  }
  if (std::fabs(value) < 1e-9 * std::max(1.0, std::fabs(step))) value = 0.0;  // no "-0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

struct Axis {
  AxisRange range;
  std::vector<double> ticks;
  double step = 1.0;
};

bool Finite(double v) { return std::isfinite(v); }

// Data extents of the series: x, the curves' y, and the bands' y (nullopt when empty).
struct Extents {
  std::optional<AxisRange> x;
  std::optional<AxisRange> line_y;
  std::optional<AxisRange> band_y;
};

void Grow(std::optional<AxisRange>& r, double v) {
  if (!Finite(v)) return;
  if (!r) {
    r = AxisRange{v, v};
  } else {
    r->min = std::min(r->min, v);
    r->max = std::max(r->max, v);
  }
}

Extents Extent(const std::vector<Series>& series) {
  Extents e;
  for (const Series& s : series) {
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      const double x = s.x.empty() ? static_cast<double>(i + 1) : s.x[i];
      if (!Finite(x)) continue;
      const double lo = s.band_low.empty() ? s.y[i] : s.band_low[i];
      const double hi = s.band_high.empty() ? s.y[i] : s.band_high[i];
      if (!Finite(s.y[i]) && !Finite(lo) && !Finite(hi)) continue;
      Grow(e.x, x);
      Grow(e.line_y, s.y[i]);
      if (!s.band_low.empty()) {
        Grow(e.band_y, lo);
        Grow(e.band_y, hi);
      }
    }
  }
  return e;
}

// The y data range: curves and bands together. When the curves never go below 0 (an
// error), the axis starts at 0 and a band reaching below (mean - sd) is clipped.
std::optional<AxisRange> YData(const Extents& e, bool& anchor_zero) {
  std::optional<AxisRange> r = e.line_y ? e.line_y : e.band_y;
  anchor_zero = !r || r->min >= 0.0;
  if (e.line_y && e.band_y) {
    r->min = std::min(r->min, e.band_y->min);
    r->max = std::max(r->max, e.band_y->max);
  }
  if (r && anchor_zero) r->min = 0.0;
  return r;
}

void Validate(const std::vector<Series>& series) {
  for (const Series& s : series) {
    if (!s.x.empty() && s.x.size() != s.y.size()) {
      throw std::invalid_argument("plot: series '" + s.label + "': x and y differ in length");
    }
    if (s.band_low.size() != s.band_high.size() ||
        (!s.band_low.empty() && s.band_low.size() != s.y.size())) {
      throw std::invalid_argument("plot: series '" + s.label +
                                  "': band must be empty or as long as y");
    }
  }
}

void ValidateRange(const std::optional<AxisRange>& r, const char* which) {
  if (r && !(Finite(r->min) && Finite(r->max) && r->min < r->max)) {
    throw std::invalid_argument(std::string("plot: ") + which + " range needs min < max");
  }
}

// An axis from a requested range (ticks inside it) or from the data extent (widened to
// ticks). `from_zero` anchors the axis at 0.
Axis MakeAxis(const std::optional<AxisRange>& requested, std::optional<AxisRange> data,
              bool from_zero, int target_ticks) {
  Axis axis;
  if (requested) {
    axis.range = *requested;
    const std::vector<double> all = NiceTicks(requested->min, requested->max, target_ticks);
    const double eps = 1e-9 * (requested->max - requested->min);
    for (const double t : all) {
      if (t >= requested->min - eps && t <= requested->max + eps) axis.ticks.push_back(t);
    }
  } else {
    AxisRange r = data.value_or(AxisRange{0.0, 1.0});
    if (from_zero) r.min = 0.0;
    if (r.max <= r.min) {
      const double pad = r.min == 0.0 ? 1.0 : 0.5 * std::fabs(r.min);
      r.max = r.min + pad;
      if (!(from_zero && r.min == 0.0)) r.min -= pad;
    }
    axis.ticks = NiceTicks(r.min, r.max, target_ticks);
    axis.range = AxisRange{axis.ticks.front(), axis.ticks.back()};
  }
  axis.step =
      axis.ticks.size() >= 2 ? axis.ticks[1] - axis.ticks[0] : (axis.range.max - axis.range.min);
  return axis;
}

// Maps data to screen inside a plot rectangle.
struct Mapping {
  Rect area;
  AxisRange x;
  AxisRange y;
  [[nodiscard]] double X(double v) const { return area.x + (v - x.min) / (x.max - x.min) * area.w; }
  [[nodiscard]] double Y(double v) const {
    return area.y + area.h - (v - y.min) / (y.max - y.min) * area.h;
  }
};

struct LegendEntry {
  std::string label;
  Rgb color;
  double line_width = 1.5;
  bool dashed = false;
  bool band = false;
};

std::vector<LegendEntry> LegendEntries(const std::vector<Series>& series) {
  std::vector<LegendEntry> entries;
  for (const Series& s : series) {
    if (s.label.empty()) continue;
    const bool seen = std::any_of(entries.begin(), entries.end(),
                                  [&](const LegendEntry& e) { return e.label == s.label; });
    if (!seen) entries.push_back({s.label, s.color, s.line_width, s.dashed, !s.band_low.empty()});
  }
  return entries;
}

void DrawLegendSample(cairo_t* cr, double x, double y, double len, const LegendEntry& e) {
  if (e.band) {
    SetColor(cr, e.color, 0.2);
    cairo_rectangle(cr, x, y - 5.0, len, 10.0);
    cairo_fill(cr);
  }
  SetColor(cr, e.color);
  cairo_set_line_width(cr, std::max(e.line_width, 1.5));
  if (e.dashed) {
    const double dashes[2] = {5.0, 3.0};
    cairo_set_dash(cr, dashes, 2, 0.0);
  }
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + len, y);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

constexpr double kLegendFont = 11.0;
constexpr double kLegendRow = 16.0;
constexpr double kLegendSample = 22.0;
constexpr double kLegendPad = 6.0;

// A boxed legend inside `area`, in the corner the data points cover least.
void DrawBoxedLegend(cairo_t* cr, const Rect& area, const std::vector<LegendEntry>& entries,
                     const std::vector<std::pair<double, double>>& points) {
  if (entries.empty()) return;
  SetFont(cr, kLegendFont);
  double text_w = 0.0;
  for (const LegendEntry& e : entries) text_w = std::max(text_w, TextWidth(cr, e.label));
  const double w = kLegendPad * 3.0 + kLegendSample + text_w;
  const double h = kLegendPad * 2.0 + kLegendRow * static_cast<double>(entries.size());
  const Rect box = EmptiestCorner(area, w, h, 6.0, points);
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
  cairo_rectangle(cr, box.x, box.y, box.w, box.h);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  double y = box.y + kLegendPad + 0.5 * kLegendRow;
  for (const LegendEntry& e : entries) {
    DrawLegendSample(cr, box.x + kLegendPad, y, kLegendSample, e);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    DrawText(cr, box.x + 2.0 * kLegendPad + kLegendSample, y, e.label, HAlign::kLeft,
             VAlign::kMiddle);
    y += kLegendRow;
  }
}

// Screen points along every curve (every ~8 px), for legend placement.
std::vector<std::pair<double, double>> CurvePoints(const std::vector<Series>& series,
                                                   const Mapping& m) {
  std::vector<std::pair<double, double>> pts;
  for (const Series& s : series) {
    bool have_prev = false;
    double px = 0.0;
    double py = 0.0;
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      const double xv = s.x.empty() ? static_cast<double>(i + 1) : s.x[i];
      if (!Finite(xv) || !Finite(s.y[i])) {
        have_prev = false;
        continue;
      }
      const double sx = m.X(xv);
      const double sy = m.Y(s.y[i]);
      if (have_prev) {
        const int n = std::max(1, static_cast<int>(std::hypot(sx - px, sy - py) / 8.0));
        for (int k = 1; k <= n; ++k) {
          const double t = static_cast<double>(k) / n;
          pts.emplace_back(px + t * (sx - px), py + t * (sy - py));
        }
      } else {
        pts.emplace_back(sx, sy);
      }
      for (const auto* band : {&s.band_low, &s.band_high}) {
        if (!band->empty() && Finite((*band)[i])) pts.emplace_back(sx, m.Y((*band)[i]));
      }
      px = sx;
      py = sy;
      have_prev = true;
    }
  }
  return pts;
}

void DrawSeries(cairo_t* cr, const Series& s, const Mapping& m) {
  const auto x_at = [&](std::size_t i) {
    return s.x.empty() ? static_cast<double>(i + 1) : s.x[i];
  };
  // Band: one filled polygon per run of finite values.
  if (!s.band_low.empty()) {
    SetColor(cr, s.color, 0.18);
    std::size_t i = 0;
    while (i < s.y.size()) {
      const auto ok = [&](std::size_t k) {
        return Finite(x_at(k)) && Finite(s.band_low[k]) && Finite(s.band_high[k]);
      };
      while (i < s.y.size() && !ok(i)) ++i;
      std::size_t j = i;
      while (j < s.y.size() && ok(j)) ++j;
      if (j > i) {
        cairo_move_to(cr, m.X(x_at(i)), m.Y(s.band_high[i]));
        for (std::size_t k = i + 1; k < j; ++k)
          cairo_line_to(cr, m.X(x_at(k)), m.Y(s.band_high[k]));
        for (std::size_t k = j; k-- > i;) cairo_line_to(cr, m.X(x_at(k)), m.Y(s.band_low[k]));
        cairo_close_path(cr);
        cairo_fill(cr);
      }
      i = j;
    }
  }
  SetColor(cr, s.color);
  cairo_set_line_width(cr, s.line_width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (s.dashed) {
    const double dashes[2] = {6.0, 4.0};
    cairo_set_dash(cr, dashes, 2, 0.0);
  }
  // Lines: one stroke per run of finite points; a run of one point becomes a dot.
  std::vector<std::pair<double, double>> run;
  const auto flush = [&]() {
    if (run.size() == 1) {
      cairo_arc(cr, run[0].first, run[0].second, s.line_width, 0.0, 2.0 * kPi);
      cairo_fill(cr);
    } else if (run.size() > 1) {
      cairo_move_to(cr, run[0].first, run[0].second);
      for (std::size_t k = 1; k < run.size(); ++k) cairo_line_to(cr, run[k].first, run[k].second);
      cairo_stroke(cr);
    }
    run.clear();
  };
  for (std::size_t i = 0; i < s.y.size(); ++i) {
    if (!Finite(x_at(i)) || !Finite(s.y[i])) {
      flush();
      continue;
    }
    run.emplace_back(m.X(x_at(i)), m.Y(s.y[i]));
  }
  flush();
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

struct PanelStyle {
  bool grid = true;
  bool legend = true;
  bool x_label = true;
  bool y_label = true;
  double title_size = 13.0;
};

// One set of axes in the cell `cell` (margins for labels are taken from it).
void DrawPanel(cairo_t* cr, const Rect& cell, const Panel& panel, const Axis& xa, const Axis& ya,
               const std::string& x_label, const std::string& y_label, const PanelStyle& style) {
  const double left = 58.0;
  const double right = 22.0;  // room for half of the last x tick label
  const double top = panel.title.empty() ? 12.0 : 28.0;
  const double bottom = x_label.empty() ? 26.0 : 42.0;  // reserved even when not drawn: rows align
  const Rect area{cell.x + left, cell.y + top, std::max(cell.w - left - right, 10.0),
                  std::max(cell.h - top - bottom, 10.0)};
  const Mapping m{area, xa.range, ya.range};

  // Plot background and grid.
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_rectangle(cr, area.x, area.y, area.w, area.h);
  cairo_fill(cr);
  cairo_set_line_width(cr, 1.0);
  if (style.grid) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    for (const double t : xa.ticks) {
      const double sx = std::round(m.X(t)) + 0.5;
      cairo_move_to(cr, sx, area.y);
      cairo_line_to(cr, sx, area.y + area.h);
    }
    for (const double t : ya.ticks) {
      const double sy = std::round(m.Y(t)) + 0.5;
      cairo_move_to(cr, area.x, sy);
      cairo_line_to(cr, area.x + area.w, sy);
    }
    cairo_stroke(cr);
  }

  // Data, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, area.x, area.y, area.w, area.h);
  cairo_clip(cr);
  for (const Series& s : panel.series) DrawSeries(cr, s, m);
  cairo_restore(cr);
  const bool has_data = std::any_of(panel.series.begin(), panel.series.end(), [](const Series& s) {
    return std::any_of(s.y.begin(), s.y.end(), [](double v) { return std::isfinite(v); });
  });
  if (!has_data && !panel.empty_note.empty()) {
    SetFont(cr, 13.0);
    cairo_set_source_rgb(cr, kEmptyNoteColor.r / 255.0, kEmptyNoteColor.g / 255.0, kEmptyNoteColor.b / 255.0);
    DrawText(cr, area.x + 0.5 * area.w, area.y + 0.5 * area.h, panel.empty_note, HAlign::kCenter, VAlign::kMiddle);
  }

  // Frame and ticks.
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, std::round(area.x) + 0.5, std::round(area.y) + 0.5, std::round(area.w),
                  std::round(area.h));
  cairo_stroke(cr);
  SetFont(cr, 10.0);
  for (const double t : xa.ticks) {
    const double sx = std::round(m.X(t)) + 0.5;
    cairo_move_to(cr, sx, area.y + area.h);
    cairo_line_to(cr, sx, area.y + area.h + 4.0);
    cairo_stroke(cr);
    DrawText(cr, sx, area.y + area.h + 6.0, FormatTick(t, xa.step), HAlign::kCenter, VAlign::kTop);
  }
  for (const double t : ya.ticks) {
    const double sy = std::round(m.Y(t)) + 0.5;
    cairo_move_to(cr, area.x - 4.0, sy);
    cairo_line_to(cr, area.x, sy);
    cairo_stroke(cr);
    DrawText(cr, area.x - 6.0, sy, FormatTick(t, ya.step), HAlign::kRight, VAlign::kMiddle);
  }

  // Labels and title.
  SetFont(cr, 11.0);
  if (style.x_label) {
    DrawText(cr, area.x + 0.5 * area.w, cell.y + cell.h - 6.0, x_label, HAlign::kCenter,
             VAlign::kBottom);
  }
  if (style.y_label) {
    DrawText(cr, cell.x + 6.0, area.y + 0.5 * area.h, y_label, HAlign::kCenter, VAlign::kTop,
             -0.5 * kPi);
  }
  if (!panel.title.empty()) {
    SetFont(cr, style.title_size, true);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    DrawText(cr, area.x + 0.5 * area.w, cell.y + 0.5 * top, panel.title, HAlign::kCenter,
             VAlign::kMiddle);
  }

  if (style.legend)
    DrawBoxedLegend(cr, area, LegendEntries(panel.series), CurvePoints(panel.series, m));
}

// --- turtlesim pictures ---------------------------------------------------------------------

// Canvas pixel centre for a world point, relative to a canvas at the origin.
double CanvasX(double x) { return WorldToPixelX(x) + 0.5; }
double CanvasY(double y) { return WorldToPixelY(y) + 0.5; }

// A small top-view turtle at (cx, cy) px heading theta (world convention, so the screen
// rotation is -theta because the canvas y axis points down). Body length about 30 px.
void DrawTurtle(cairo_t* cr, double cx, double cy, double theta, Rgb outline) {
  const Rgb shell{92, 164, 76};
  const Rgb skin{150, 200, 110};
  const Rgb dark{28, 66, 30};
  cairo_save(cr);
  cairo_translate(cr, cx, cy);
  cairo_rotate(cr, -theta);
  cairo_set_line_width(cr, 1.2);
  // Legs and tail under the shell.
  const double legs[4][2] = {{7.0, 9.5}, {7.0, -9.5}, {-7.0, 9.5}, {-7.0, -9.5}};
  for (const auto& leg : legs) {
    cairo_save(cr);
    cairo_translate(cr, leg[0], leg[1]);
    cairo_scale(cr, 4.2, 3.0);
    cairo_arc(cr, 0.0, 0.0, 1.0, 0.0, 2.0 * kPi);
    cairo_restore(cr);
    FillAndStroke(cr, skin, dark);
  }
  cairo_move_to(cr, -11.0, 2.5);
  cairo_line_to(cr, -17.0, 0.0);
  cairo_line_to(cr, -11.0, -2.5);
  cairo_close_path(cr);
  FillAndStroke(cr, skin, dark);
  // Head with eyes.
  cairo_arc(cr, 15.0, 0.0, 5.0, 0.0, 2.0 * kPi);
  FillAndStroke(cr, skin, dark);
  for (const double ey : {2.2, -2.2}) {
    cairo_arc(cr, 17.0, ey, 1.0, 0.0, 2.0 * kPi);
    cairo_fill(cr);
  }
  // Shell: an oval with a hexagonal scute and spokes.
  cairo_save(cr);
  cairo_scale(cr, 12.0, 10.0);
  cairo_arc(cr, 0.0, 0.0, 1.0, 0.0, 2.0 * kPi);
  cairo_restore(cr);
  cairo_set_line_width(cr, 2.0);
  FillAndStroke(cr, shell, outline);
  SetColor(cr, dark, 0.8);
  cairo_set_line_width(cr, 1.0);
  for (int k = 0; k < 6; ++k) {
    const double a = kPi / 3.0 * k;
    const double hx = 5.0 * std::cos(a);
    const double hy = 4.2 * std::sin(a);
    if (k == 0) {
      cairo_move_to(cr, hx, hy);
    } else {
      cairo_line_to(cr, hx, hy);
    }
  }
  cairo_close_path(cr);
  for (int k = 0; k < 6; ++k) {
    const double a = kPi / 3.0 * k;
    cairo_move_to(cr, 5.0 * std::cos(a), 4.2 * std::sin(a));
    cairo_line_to(cr, 11.0 * std::cos(a), 9.2 * std::sin(a));
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

// Goal marker parts: a cross on the goal point, a ring around it (wide enough for a turtle
// to sit inside) and an arrow along the goal heading, each with a dark under-stroke for
// contrast against the blue canvas and white traces.
struct GoalParts {
  bool cross = true;
  bool ring = true;
  bool heading = true;
  double cross_arm = 6.0;
  double ring_radius = 21.0;
};

void DrawGoalGlyph(cairo_t* cr, double cx, double cy, double theta, Rgb color,
                   const GoalParts& parts) {
  cairo_save(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 0) {
      cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.45);
      cairo_set_line_width(cr, 4.0);
    } else {
      SetColor(cr, color);
      cairo_set_line_width(cr, 2.0);
    }
    if (parts.ring) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, cx, cy, parts.ring_radius, 0.0, 2.0 * kPi);
    }
    if (parts.cross) {
      const double c = parts.cross_arm;
      cairo_move_to(cr, cx - c, cy - c);
      cairo_line_to(cr, cx + c, cy + c);
      cairo_move_to(cr, cx - c, cy + c);
      cairo_line_to(cr, cx + c, cy - c);
    }
    if (parts.heading) {
      const double ux = std::cos(theta);
      const double uy = -std::sin(theta);  // canvas y points down
      const double r0 = parts.ring ? parts.ring_radius : parts.cross_arm + 2.0;
      const double tx = cx + ux * (r0 + 16.0);
      const double ty = cy + uy * (r0 + 16.0);
      cairo_move_to(cr, cx + ux * r0, cy + uy * r0);
      cairo_line_to(cr, tx, ty);
      const double hx = -ux * 7.0;
      const double hy = -uy * 7.0;
      cairo_move_to(cr, tx + hx - uy * 4.5, ty + hy + ux * 4.5);
      cairo_line_to(cr, tx, ty);
      cairo_line_to(cr, tx + hx + uy * 4.5, ty + hy - ux * 4.5);
    }
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

void StrokeTrace(cairo_t* cr, const TrajectoryTrace& t) {
  if (t.poses.size() < 2) return;
  cairo_save(cr);
  SetColor(cr, t.color);
  cairo_set_line_width(cr, t.width_px);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (t.dashed) {
    const double dashes[2] = {3.0 * t.width_px, 2.5 * t.width_px};
    cairo_set_dash(cr, dashes, 2, 0.0);
  }
  bool pen_down = false;
  for (const TurtlePose& p : t.poses) {
    if (!Finite(p.x) || !Finite(p.y)) {
      pen_down = false;
      continue;
    }
    if (pen_down) {
      cairo_line_to(cr, CanvasX(p.x), CanvasY(p.y));
    } else {
      cairo_move_to(cr, CanvasX(p.x), CanvasY(p.y));
      pen_down = true;
    }
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

// One turtlesim canvas at the origin. `title` is drawn in the corner when non-empty.
void DrawScene(cairo_t* cr, const TrajectoryScene& scene, const TrajectoryPlotOptions& options,
               const std::string& title) {
  const double size = kWorldPixels;
  cairo_save(cr);
  cairo_rectangle(cr, 0.0, 0.0, size, size);
  cairo_clip(cr);
  SetColor(cr, options.background);
  cairo_paint(cr);

  // Pen trails as turtlesim paints them: butt-free round strokes per segment.
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const TrailSegment& s : scene.trails) {
    SetColor(cr, s.color);
    cairo_set_line_width(cr, std::max(s.width_px, 1));
    cairo_move_to(cr, CanvasX(s.x0), CanvasY(s.y0));
    cairo_line_to(cr, CanvasX(s.x1), CanvasY(s.y1));
    cairo_stroke(cr);
  }

  // The goal's cross goes under the traces and turtles, its ring and heading arrow over
  // them, so a turtle that reached the goal sits visibly inside the ring.
  const auto goal_ok = [](const GoalMarker& g) {
    return Finite(g.x) && Finite(g.y) && Finite(g.theta);
  };
  GoalParts under;
  under.ring = false;
  under.heading = false;
  GoalParts over;
  over.cross = false;
  for (const GoalMarker& g : scene.goals) {
    if (goal_ok(g)) DrawGoalGlyph(cr, CanvasX(g.x), CanvasY(g.y), g.theta, g.color, under);
  }
  for (const TrajectoryTrace& t : scene.traces) StrokeTrace(cr, t);
  for (const TrajectoryTrace& t : scene.traces) {
    if (!t.draw_turtle || t.poses.empty()) continue;
    const TurtlePose& p = t.poses.back();
    if (Finite(p.x) && Finite(p.y) && Finite(p.theta)) {
      // At a wall the glyph (18 px from its centre to the head's tip) would be cut by the
      // panel's edge: it is drawn whole, touching the edge (the path shows the true end).
      constexpr double kReach = 19.0;
      const double cx = std::clamp(CanvasX(p.x), kReach, size - kReach);
      const double cy = std::clamp(CanvasY(p.y), kReach, size - kReach);
      DrawTurtle(cr, cx, cy, p.theta, t.color);
    }
  }
  for (const GoalMarker& g : scene.goals) {
    over.heading = g.show_heading;
    if (goal_ok(g)) DrawGoalGlyph(cr, CanvasX(g.x), CanvasY(g.y), g.theta, g.color, over);
  }

  // Goal labels after the turtles, so they stay legible; placed toward the canvas centre.
  SetFont(cr, 12.0, true);
  for (const GoalMarker& g : scene.goals) {
    if (g.label.empty() || !Finite(g.x) || !Finite(g.y)) continue;
    const double cx = CanvasX(g.x);
    const double cy = CanvasY(g.y);
    const bool right_side = cx < 0.5 * size;
    const bool below = cy < 0.5 * size;
    const double tx = cx + (right_side ? 24.0 : -24.0);
    const double ty = cy + (below ? 30.0 : -30.0);
    const HAlign h = right_side ? HAlign::kLeft : HAlign::kRight;
    cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.55);
    DrawText(cr, tx + 1.0, ty + 1.0, g.label, h, VAlign::kMiddle);
    SetColor(cr, g.color);
    DrawText(cr, tx, ty, g.label, h, VAlign::kMiddle);
  }

  if (options.axes) {  // the scale: turtlesim units along the bottom and the left edge
    SetFont(cr, 10.0);
    cairo_set_line_width(cr, 1.0);
    const int units = static_cast<int>(std::floor(kWorldSize));
    for (int u = 0; u <= units; ++u) {
      const double px = CanvasX(u);
      const double py = CanvasY(u);
      const double len = u % 2 == 0 ? 7.0 : 4.0;
      cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
      cairo_move_to(cr, px, size);
      cairo_line_to(cr, px, size - len);
      cairo_move_to(cr, 0.0, py);
      cairo_line_to(cr, len, py);
      cairo_stroke(cr);
      if (u % 2 == 0 && u > 0 && u < units) {
        if (u <= 8) DrawText(cr, px, size - 9.0, std::to_string(u), HAlign::kCenter, VAlign::kBottom);  // 10: the caption's place
        DrawText(cr, 10.0, py, std::to_string(u), HAlign::kLeft, VAlign::kMiddle);
      }
    }
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
    DrawText(cr, size - 6.0, size - 9.0, "x (turtlesim units)", HAlign::kRight, VAlign::kBottom);
    DrawText(cr, 10.0, CanvasY(units) + 2.0, "y", HAlign::kLeft, VAlign::kTop);
  }

  if (!scene.note.empty()) {
    SetFont(cr, 13.0, true);
    cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.45);
    const double w = TextWidth(cr, scene.note) + 16.0;
    cairo_rectangle(cr, 0.5 * (size - w), 0.5 * size + 40.0, w, 24.0);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    DrawText(cr, 0.5 * size, 0.5 * size + 52.0, scene.note, HAlign::kCenter, VAlign::kMiddle);
  }

  if (!title.empty()) {
    SetFont(cr, 14.0, true);
    cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.5);
    DrawText(cr, 11.0, 11.0, title, HAlign::kLeft, VAlign::kTop);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    DrawText(cr, 10.0, 10.0, title, HAlign::kLeft, VAlign::kTop);
  }

  if (options.legend) {
    struct Entry {
      std::string label;
      const TrajectoryTrace* trace;  // null: the goal entry
      Rgb color;
    };
    std::vector<Entry> entries;
    for (const TrajectoryTrace& t : scene.traces) {
      if (!t.label.empty()) entries.push_back({t.label, &t, t.color});
    }
    if (!scene.goals.empty()) entries.push_back({"goal", nullptr, scene.goals.front().color});
    if (!entries.empty()) {
      SetFont(cr, 12.0);
      double text_w = 0.0;
      for (const Entry& e : entries) text_w = std::max(text_w, TextWidth(cr, e.label));
      const double row = 18.0;
      const double sample = 26.0;
      const double w = 3.0 * kLegendPad + sample + text_w;
      const double h = 2.0 * kLegendPad + row * static_cast<double>(entries.size());
      std::vector<std::pair<double, double>> pts;
      for (const TrajectoryTrace& t : scene.traces) {
        for (const TurtlePose& p : t.poses) pts.emplace_back(CanvasX(p.x), CanvasY(p.y));
      }
      for (const GoalMarker& g : scene.goals) {
        // A goal's glyph and label occupy a neighbourhood; weight it heavily.
        for (int k = 0; k < 50; ++k) pts.emplace_back(CanvasX(g.x), CanvasY(g.y));
      }
      for (const TrailSegment& s : scene.trails) pts.emplace_back(CanvasX(s.x1), CanvasY(s.y1));
      const double top_margin = title.empty() ? 8.0 : 34.0;
      Rect area{0.0, 0.0, size, size};
      Rect box = EmptiestCorner(area, w, h, 8.0, pts);
      if (box.y < top_margin && box.x < 0.5 * size) box.y = top_margin;  // keep the title clear
      cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.35);
      cairo_rectangle(cr, box.x, box.y, box.w, box.h);
      cairo_fill(cr);
      double y = box.y + kLegendPad + 0.5 * row;
      for (const Entry& e : entries) {
        const double sx = box.x + kLegendPad;
        if (e.trace != nullptr) {
          SetColor(cr, e.color);
          cairo_set_line_width(cr, std::max(e.trace->width_px, 1.5));
          if (e.trace->dashed) {
            const double dashes[2] = {3.0 * e.trace->width_px, 2.5 * e.trace->width_px};
            cairo_set_dash(cr, dashes, 2, 0.0);
          }
          cairo_move_to(cr, sx, y);
          cairo_line_to(cr, sx + sample, y);
          cairo_stroke(cr);
          cairo_set_dash(cr, nullptr, 0, 0.0);
        } else {
          GoalParts mini;
          mini.heading = false;
          mini.cross_arm = 3.5;
          mini.ring_radius = 6.5;
          DrawGoalGlyph(cr, sx + 0.5 * sample, y, 0.0, e.color, mini);
        }
        cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
        DrawText(cr, sx + sample + kLegendPad, y, e.label, HAlign::kLeft, VAlign::kMiddle);
        y += row;
      }
    }
  }
  cairo_restore(cr);
}

void CheckFormats(const std::vector<ImageFormat>& formats) {
  if (formats.empty()) throw std::invalid_argument("plot: no output format requested");
}

}  // namespace

// --- public ---------------------------------------------------------------------------------

Rgb SeriesColor(std::size_t index) {
  static constexpr Rgb kPalette[8] = {{0, 114, 178},   {213, 94, 0},  {0, 158, 115},
                                      {204, 121, 167}, {230, 159, 0}, {86, 180, 233},
                                      {120, 120, 120}, {0, 0, 0}};
  return kPalette[index % 8];
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!Finite(lo) || !Finite(hi)) throw std::invalid_argument("NiceTicks: non-finite range");
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) {
    const double pad = lo == 0.0 ? 1.0 : 0.5 * std::fabs(lo);
    lo -= pad;
    hi += pad;
  }
  target = std::max(target, 1);
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  double nice = 10.0;
  if (f <= 1.0) {
    nice = 1.0;
  } else if (f <= 2.0) {
    nice = 2.0;
  } else if (f <= 2.5) {
    nice = 2.5;
  } else if (f <= 5.0) {
    nice = 5.0;
  }
  const double step = nice * magnitude;
  const double first = std::floor(lo / step + 1e-9) * step;
  const double last = std::ceil(hi / step - 1e-9) * step;
  const long count = std::min(1000L, std::lround((last - first) / step));
  std::vector<double> ticks;
  for (long i = 0; i <= count; ++i) {
    double t = first + static_cast<double>(i) * step;
    if (std::fabs(t) < 1e-12 * step) t = 0.0;
    ticks.push_back(t);
  }
  return ticks;
}

std::vector<std::string> PlotLines(const std::string& path_stem, const std::vector<Series>& series,
                                   const LinePlotOptions& options) {
  Validate(series);
  ValidateRange(options.x_range, "x");
  ValidateRange(options.y_range, "y");
  CheckFormats(options.formats);
  if (options.width_px <= 0 || options.height_px <= 0) {
    throw std::invalid_argument("PlotLines: width_px and height_px must be positive");
  }
  const Extents ext = Extent(series);
  bool anchor = true;
  const std::optional<AxisRange> yr = YData(ext, anchor);
  const Axis xa = MakeAxis(options.x_range, ext.x, false, 6);
  const Axis ya = MakeAxis(options.y_range, yr, anchor, 6);
  const Panel panel{options.title, series};
  const double w = options.width_px;
  const double h = options.height_px;
  PanelStyle style;
  style.grid = options.grid;
  style.legend = options.legend;
  style.title_size = 15.0;
  return Render(path_stem, w, h, options.png_scale, options.formats, [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_paint(cr);
    DrawPanel(cr, Rect{0.0, 0.0, w, h}, panel, xa, ya, options.x_label, options.y_label, style);
  });
}

std::vector<std::string> PlotPanels(const std::string& path_stem, const std::vector<Panel>& panels,
                                    const PanelGridOptions& options) {
  if (panels.empty()) throw std::invalid_argument("PlotPanels: no panels");
  if (options.columns <= 0 || options.panel_width_px <= 0 || options.panel_height_px <= 0) {
    throw std::invalid_argument("PlotPanels: columns and panel sizes must be positive");
  }
  ValidateRange(options.x_range, "x");
  ValidateRange(options.y_range, "y");
  CheckFormats(options.formats);
  std::vector<Series> all;
  for (const Panel& p : panels) {
    Validate(p.series);
    all.insert(all.end(), p.series.begin(), p.series.end());
  }
  const Extents ext = Extent(all);
  bool anchor = true;
  const std::optional<AxisRange> yr = YData(ext, anchor);
  const Axis xa = MakeAxis(options.x_range, ext.x, false, 5);
  const Axis shared_y = MakeAxis(options.y_range, yr, anchor, 5);

  const std::size_t n = panels.size();
  const std::size_t cols = std::min(n, static_cast<std::size_t>(options.columns));
  const std::size_t rows = (n + cols - 1) / cols;
  const double cell_w = options.panel_width_px;
  const double cell_h = options.panel_height_px;
  const double title_h = options.title.empty() ? 0.0 : 34.0;
  const std::vector<LegendEntry> legend =
      options.shared_legend ? LegendEntries(all) : std::vector<LegendEntry>{};
  const double width = cell_w * static_cast<double>(cols);
  // Shared legend rows: measured with a scratch context so the canvas height is known.
  std::vector<std::vector<const LegendEntry*>> legend_rows;
  std::vector<double> legend_row_w;
  if (!legend.empty()) {
    SurfacePtr scratch(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1));
    ContextPtr cr(cairo_create(scratch.get()));
    SetFont(cr.get(), 12.0);
    double row_w = 0.0;
    legend_rows.emplace_back();
    for (const LegendEntry& e : legend) {
      const double ew = kLegendSample + 6.0 + TextWidth(cr.get(), e.label) + 22.0;
      if (row_w > 0.0 && row_w + ew > width - 20.0) {
        legend_row_w.push_back(row_w);
        legend_rows.emplace_back();
        row_w = 0.0;
      }
      legend_rows.back().push_back(&e);
      row_w += ew;
    }
    legend_row_w.push_back(row_w);
  }
  const double legend_h =
      legend_rows.empty() ? 0.0 : 10.0 + 20.0 * static_cast<double>(legend_rows.size());
  const double height = title_h + cell_h * static_cast<double>(rows) + legend_h;

  return Render(path_stem, width, height, options.png_scale, options.formats, [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_paint(cr);
    if (!options.title.empty()) {
      SetFont(cr, 16.0, true);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      DrawText(cr, 0.5 * width, 0.5 * title_h + 2.0, options.title, HAlign::kCenter,
               VAlign::kMiddle);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t r = i / cols;
      const std::size_t c = i % cols;
      const Rect cell{cell_w * static_cast<double>(c), title_h + cell_h * static_cast<double>(r),
                      cell_w, cell_h};
      Axis ya = shared_y;
      if (!options.share_y) {
        bool panel_anchor = true;
        const std::optional<AxisRange> pyr = YData(Extent(panels[i].series), panel_anchor);
        ya = MakeAxis(options.y_range, pyr, panel_anchor, 5);
      }
      PanelStyle style;
      style.grid = options.grid;
      style.legend = !options.shared_legend;
      style.x_label = i + cols >= n;  // no panel below this one
      style.y_label = c == 0 || !options.share_y;
      style.title_size = 12.0;
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      DrawPanel(cr, cell, panels[i], xa, ya, options.x_label, options.y_label, style);
    }
    if (!legend_rows.empty()) {
      SetFont(cr, 12.0);
      double y = title_h + cell_h * static_cast<double>(rows) + 5.0 + 10.0;
      for (std::size_t r = 0; r < legend_rows.size(); ++r) {
        double x = 0.5 * (width - legend_row_w[r]) + 11.0;
        for (const LegendEntry* e : legend_rows[r]) {
          DrawLegendSample(cr, x, y, kLegendSample, *e);
          cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
          DrawText(cr, x + kLegendSample + 6.0, y, e->label, HAlign::kLeft, VAlign::kMiddle);
          x += kLegendSample + 6.0 + TextWidth(cr, e->label) + 22.0;
        }
        y += 20.0;
      }
    }
  });
}

std::vector<std::string> DrawTrajectories(const std::string& path_stem,
                                          const TrajectoryScene& scene,
                                          const TrajectoryPlotOptions& options) {
  CheckFormats(options.formats);
  const double size = kWorldPixels;
  return Render(path_stem, size, size, options.png_scale, options.formats,
                [&](cairo_t* cr) { DrawScene(cr, scene, options, scene.title); });
}

std::vector<std::string> DrawTrajectoryPanels(const std::string& path_stem,
                                              const std::vector<TrajectoryScene>& scenes,
                                              const TrajectoryPlotOptions& options) {
  if (scenes.empty()) throw std::invalid_argument("DrawTrajectoryPanels: no scenes");
  if (options.columns <= 0) throw std::invalid_argument("DrawTrajectoryPanels: columns <= 0");
  CheckFormats(options.formats);
  const double size = kWorldPixels;
  const double gap = 10.0;
  const double caption = 30.0;
  const std::size_t n = scenes.size();
  const std::size_t cols = std::min(n, static_cast<std::size_t>(options.columns));
  const std::size_t rows = (n + cols - 1) / cols;
  const double width = gap + (size + gap) * static_cast<double>(cols);
  const double height = gap + (size + caption + gap) * static_cast<double>(rows);
  return Render(path_stem, width, height, options.png_scale, options.formats, [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_paint(cr);
    for (std::size_t i = 0; i < n; ++i) {
      const double ox = gap + (size + gap) * static_cast<double>(i % cols);
      const double oy = gap + (size + caption + gap) * static_cast<double>(i / cols);
      cairo_save(cr);
      cairo_translate(cr, ox, oy);
      DrawScene(cr, scenes[i], options, "");
      cairo_restore(cr);
      SetFont(cr, 14.0);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      DrawText(cr, ox + 0.5 * size, oy + size + 0.5 * caption, scenes[i].title, HAlign::kCenter,
               VAlign::kMiddle);
    }
  });
}

}  // namespace beckon::host
