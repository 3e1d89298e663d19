#pragma once
// Figures with cairo: Fig. 9-style learning curves (one plot, or a grid of panels sharing a
// y range) and Fig. 10-style turtlesim trajectory pictures.
//
// Every function draws the same picture to each requested format and writes
// `<path_stem>.png` (cairo image surface) and/or `<path_stem>.svg` (cairo SVG surface),
// returning the paths written. The stem gets the extension appended as is; its directory
// must exist. Text uses cairo's toy font API with the "sans-serif" face.
//
// Errors: std::invalid_argument for malformed input (e.g. a band whose length differs from
// its series, no formats, non-positive sizes), std::runtime_error when cairo fails to
// create or write a file. Non-finite data values are skipped (they break a line).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "robot/turtlesim.h"

namespace beckon::host {

enum class ImageFormat { kPng, kSvg };

/// A closed interval of an axis, min < max.
struct AxisRange {
  double min = 0.0;
  double max = 1.0;
};

// --- learning curves (Fig. 9) ---------------------------------------------------------------

/// One curve. y[i] is plotted at x[i], or at i + 1 when x is empty (epochs count from 1).
struct Series {
  std::string label;  ///< legend text; an empty label is left out of the legend
  Rgb color{31, 119, 180};
  std::vector<double> y;
  std::vector<double> x;  ///< empty, or y.size() values
  /// Optional shaded band (e.g. mean +- 1 std): both empty, or both y.size() values.
  std::vector<double> band_low;
  std::vector<double> band_high;
  double line_width = 1.5;  ///< px
  bool dashed = false;
};

/// One set of axes: its title and curves.
struct Panel {
  std::string title;
  std::vector<Series> series;
  /// Written in the middle of a panel none of whose series has a finite point, so an empty
  /// panel reads as "nothing was measured here" rather than as a drawing error.
  std::string empty_note = "no data";
};

/// The colour of a panel's empty_note (exposed for tests).
inline constexpr Rgb kEmptyNoteColor{96, 112, 140};  // slate: no antialiased grey or series colour gives it

/// A suggested palette for up to 8 series (colour-blind friendly, after Okabe & Ito).
[[nodiscard]] Rgb SeriesColor(std::size_t index);

/// "Nice" tick values (1, 2, 2.5 or 5 times a power of ten) covering [lo, hi] with about
/// `target` intervals; the first tick is <= lo, the last >= hi. Exposed for tests.
[[nodiscard]] std::vector<double> NiceTicks(double lo, double hi, int target = 5);

struct LinePlotOptions {
  std::string title;
  std::string x_label = "epoch";
  std::string y_label = "average error";
  /// Axis ranges; when unset they follow the data, widened to nice tick values (y from 0
  /// when all data are >= 0, the usual case for an error).
  std::optional<AxisRange> x_range;
  std::optional<AxisRange> y_range;
  int width_px = 720;
  int height_px = 450;
  double png_scale = 1.0;  ///< PNG pixels per drawing unit (2 for a sharper PNG)
  bool legend = true;      ///< placed in the plot corner the curves cover least
  bool grid = true;
  std::vector<ImageFormat> formats{ImageFormat::kPng, ImageFormat::kSvg};
};

/// A single learning-curve plot of `series`. The PNG is width_px*png_scale wide.
std::vector<std::string> PlotLines(const std::string& path_stem, const std::vector<Series>& series,
                                   const LinePlotOptions& options = {});

struct PanelGridOptions {
  std::string title;                      ///< figure title above the grid
  std::string x_label = "epoch";          ///< under every panel
  std::string y_label = "average error";  ///< left of every panel
  int columns = 3;                        ///< panels per row; rows follow from the count
  int panel_width_px = 340;               ///< one cell, axes labels included
  int panel_height_px = 260;
  /// All panels share one x range and, when share_y, one y range (given, or the union of
  /// the data), so rows and columns compare at a glance.
  std::optional<AxisRange> x_range;
  std::optional<AxisRange> y_range;
  bool share_y = true;
  /// One legend under the grid (the union of series labels, first colour wins) instead of
  /// one per panel.
  bool shared_legend = true;
  bool grid = true;
  double png_scale = 1.0;
  std::vector<ImageFormat> formats{ImageFormat::kPng, ImageFormat::kSvg};
};

/// Small multiples (Fig. 9 has 3 x 3): panels fill the grid row by row.
std::vector<std::string> PlotPanels(const std::string& path_stem, const std::vector<Panel>& panels,
                                    const PanelGridOptions& options = {});

// --- turtlesim trajectories (Fig. 10) -------------------------------------------------------

/// A trajectory in world units, e.g. MoveResult::path. Drawn as a polyline; when
/// draw_turtle, a turtle sits at the last pose, heading poses.back().theta.
struct TrajectoryTrace {
  std::string label;
  Rgb color{255, 255, 255};
  double width_px = 2.0;  ///< 0 draws no line (e.g. when the pen trail already shows it)
  std::vector<TurtlePose> poses;
  bool dashed = false;
  bool draw_turtle = true;
};

/// A goal configuration in world units: a ring with a cross, and an arrow for the heading.
struct GoalMarker {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
  std::string label;  ///< written next to the marker (e.g. "come closer")
  Rgb color{255, 214, 10};
  bool show_heading = true;
};

/// One 500 x 500 turtlesim canvas.
struct TrajectoryScene {
  std::string title;                 ///< small text in the top-left corner (may be empty)
  /// Written in the middle of the world when set: why a panel shows no path (e.g. the learned
  /// action is the start pose), so an empty panel is explained, not a drawing error.
  std::string note;
  std::vector<TrailSegment> trails;  ///< raw pen trails (e.g. TurtleSim::trails()), drawn first
  std::vector<TrajectoryTrace> traces;
  std::vector<GoalMarker> goals;
};

struct TrajectoryPlotOptions {
  Rgb background = kBackground;
  bool legend = true;      ///< traces and goals with a label, in the emptiest corner
  /// A scale along the bottom and left edges: world x and y in turtlesim units, a tick every
  /// unit, numbered every two.
  bool axes = true;
  double png_scale = 1.0;  ///< 1: the PNG is exactly 500 x 500 px, like the turtlesim window
  int columns = 3;         ///< DrawTrajectoryPanels only
  std::vector<ImageFormat> formats{ImageFormat::kPng, ImageFormat::kSvg};
};

/// A turtlesim-look picture: world (x, y) maps to pixel (45 x, 499 - 45 y).
std::vector<std::string> DrawTrajectories(const std::string& path_stem,
                                          const TrajectoryScene& scene,
                                          const TrajectoryPlotOptions& options = {});

/// Several canvases side by side (Fig. 10 (a)-(c)), `columns` per row, each with its title
/// as a caption underneath.
std::vector<std::string> DrawTrajectoryPanels(const std::string& path_stem,
                                              const std::vector<TrajectoryScene>& scenes,
                                              const TrajectoryPlotOptions& options = {});

}  // namespace beckon::host
