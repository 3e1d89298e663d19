// Plots with cairo: learning curves (Fig. 9 style) and turtlesim trajectories (Fig. 10 style).
// Outputs go to a fresh temporary directory, removed afterwards, unless
// BECKON_TEST_OUTPUT_DIR names a directory to keep them in (to look at them).
#include "experiments/plot.h"

#include <cairo.h>
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "datasets/dataset.h"
#include "experiments/experiment.h"
#include "formats/temp_dir.h"
#include "robot/turtlesim.h"

namespace bh = beckon::host;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A per-test output directory.
class OutDir {
 public:
  OutDir() {
    if (const char* keep = std::getenv("BECKON_TEST_OUTPUT_DIR"); keep != nullptr && *keep) {
      path_ = keep;
      fs::create_directories(path_);
    } else {
      temp_.emplace("beckon-plot");
      path_ = temp_->path();
    }
  }
  [[nodiscard]] std::string Stem(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
  std::optional<beckon::host::TempDir> temp_;  // removed at scope end; a kept folder is not
};

// A PNG read back through cairo.
class Png {
 public:
  explicit Png(const std::string& file)
      : surface_(cairo_image_surface_create_from_png(file.c_str())) {}
  ~Png() { cairo_surface_destroy(surface_); }
  Png(const Png&) = delete;
  Png& operator=(const Png&) = delete;
  [[nodiscard]] bool ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
  [[nodiscard]] int width() const { return cairo_image_surface_get_width(surface_); }
  [[nodiscard]] int height() const { return cairo_image_surface_get_height(surface_); }
  // Un-premultiplied colour of pixel (x, y); opaque pixels come back exact.
  [[nodiscard]] bh::Rgb At(int x, int y) const {
    cairo_surface_flush(surface_);
    const unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    std::uint32_t px = 0;
    std::memcpy(&px, data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4);
    const auto channel = [&](int shift) {
      return static_cast<std::uint8_t>((px >> shift) & 0xffu);
    };
    return bh::Rgb{channel(16), channel(8), channel(0)};
  }
  [[nodiscard]] int Alpha(int x, int y) const {
    const unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    std::uint32_t px = 0;
    std::memcpy(&px, data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4);
    return static_cast<int>(px >> 24);
  }
  [[nodiscard]] int Count(bh::Rgb c) const {
    int n = 0;
    for (int y = 0; y < height(); ++y) {
      for (int x = 0; x < width(); ++x) n += At(x, y) == c ? 1 : 0;
    }
    return n;
  }

 private:
  cairo_surface_t* surface_;
};

std::string ReadFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void CheckSvg(const std::string& file) {
  REQUIRE(fs::exists(file));
  const std::string svg = ReadFile(file);
  CHECK(svg.size() > 2000);
  const bool starts = svg.rfind("<?xml", 0) == 0 || svg.rfind("<svg", 0) == 0;
  CHECK(starts);
  CHECK(svg.find("<svg") != std::string::npos);
  CHECK(svg.find("</svg>") != std::string::npos);
}

// A decaying learning curve with noise-free shape, like Fig. 9.
std::vector<double> Curve(double start, double rate, int n, double floor_value) {
  std::vector<double> y;
  for (int i = 0; i < n; ++i)
    y.push_back(floor_value + (start - floor_value) * std::exp(-rate * i));
  return y;
}

bh::Series CurveSeries(const std::string& label, std::size_t color, double rate, bool band) {
  bh::Series s;
  s.label = label;
  s.color = bh::SeriesColor(color);
  s.y = Curve(5.586, rate, 250, 0.05);
  s.line_width = 3.0;  // wide enough that some pixels are solid colour
  if (band) {
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      const double sd = 0.15 * s.y[i] + 0.05;
      s.band_low.push_back(s.y[i] - sd);
      s.band_high.push_back(s.y[i] + sd);
    }
  }
  return s;
}

// World pose of an action relative to turtle1's spawn.
bh::TurtlePose Abs(double x, double y, double theta) {
  return bh::TurtlePose{bh::kSpawnX + x, bh::kSpawnY + y, theta, 0.0, 0.0};
}

// A straight spawn-to-goal trace, as MoveToAction records (without the rotations).
bh::TrajectoryTrace Line(const std::string& label, bh::Rgb color, double x, double y) {
  bh::TrajectoryTrace t;
  t.label = label;
  t.color = color;
  for (int i = 0; i <= 20; ++i) {
    const double f = i / 20.0;
    t.poses.push_back(Abs(f * x, f * y, std::atan2(y, x)));
  }
  return t;
}

int Px(double x) { return static_cast<int>(std::floor(bh::WorldToPixelX(x))); }
int Py(double y) { return static_cast<int>(std::floor(bh::WorldToPixelY(y))); }

}  // namespace

TEST_CASE("plot: nice ticks") {
  const std::vector<double> a = bh::NiceTicks(0.0, 5.586, 6);
  REQUIRE(a.size() == 7);
  CHECK(a.front() == 0.0);
  CHECK(a.back() == 6.0);
  const std::vector<double> b = bh::NiceTicks(1.0, 250.0, 5);
  REQUIRE(b.size() == 6);
  CHECK(b[1] == 50.0);
  CHECK(b.back() == 250.0);
  const std::vector<double> c = bh::NiceTicks(-0.013, 0.021, 4);
  CHECK(c.front() <= -0.013);
  CHECK(c.back() >= 0.021);
  CHECK(c[1] - c[0] == doctest::Approx(0.01));
  CHECK(bh::NiceTicks(3.0, 3.0).size() >= 2);
}

TEST_CASE("plot: learning curves write PNG and SVG") {
  OutDir out;
  std::vector<bh::Series> series{CurveSeries("come closer", 0, 0.08, true),
                                 CurveSeries("go away", 1, 0.03, true),
                                 CurveSeries("stop", 2, 0.015, false)};
  series[2].dashed = true;
  bh::LinePlotOptions opt;
  opt.title = "Ideal data, GNG, large neighbourhood (mean \xC2\xB1 1 sd, 100 runs)";
  const std::vector<std::string> files = bh::PlotLines(out.Stem("curves"), series, opt);
  REQUIRE(files.size() == 2);
  CHECK(files[0] == out.Stem("curves") + ".png");
  CHECK(files[1] == out.Stem("curves") + ".svg");

  Png png(files[0]);
  REQUIRE(png.ok());
  CHECK(png.width() == 720);
  CHECK(png.height() == 450);
  CHECK(png.Alpha(1, 1) == 255);
  CHECK(png.At(1, 1) == bh::Rgb{255, 255, 255});  // figure margin
  // Each curve's colour shows up as solid pixels (line width 1.5 gives some exact ones).
  CHECK(png.Count(series[0].color) > 50);
  CHECK(png.Count(series[1].color) > 50);
  CHECK(png.Count(series[2].color) > 20);
  CheckSvg(files[1]);

  // Only the requested format; a 2x PNG.
  bh::LinePlotOptions png_only;
  png_only.formats = {bh::ImageFormat::kPng};
  png_only.png_scale = 2.0;
  png_only.y_range = bh::AxisRange{0.0, 8.0};
  const auto one = bh::PlotLines(out.Stem("curves_2x"), series, png_only);
  REQUIRE(one.size() == 1);
  CHECK_FALSE(fs::exists(out.Stem("curves_2x") + ".svg"));
  Png png2(one[0]);
  REQUIRE(png2.ok());
  CHECK(png2.width() == 1440);
  CHECK(png2.height() == 900);
}

TEST_CASE("plot: curves with gaps, single points, explicit x and empty input") {
  OutDir out;
  bh::Series s;
  s.label = "sparse";
  s.x = {0.0, 10.0, 20.0, 30.0, 40.0};
  s.y = {4.0, std::nan(""), 2.0, std::nan(""), 1.0};
  bh::LinePlotOptions opt;
  opt.formats = {bh::ImageFormat::kPng};
  CHECK(bh::PlotLines(out.Stem("gaps"), {s}, opt).size() == 1);
  CHECK(bh::PlotLines(out.Stem("empty"), {}, opt).size() == 1);
}

TEST_CASE("plot: malformed input and unwritable paths throw") {
  OutDir out;
  bh::Series s;
  s.y = {1.0, 2.0, 3.0};
  s.band_low = {0.5, 1.5};
  s.band_high = {1.5, 2.5};
  CHECK_THROWS_AS(bh::PlotLines(out.Stem("bad"), {s}, {}), std::invalid_argument);
  bh::Series ok;
  ok.y = {1.0, 2.0};
  bh::LinePlotOptions no_format;
  no_format.formats.clear();
  CHECK_THROWS_AS(bh::PlotLines(out.Stem("none"), {ok}, no_format), std::invalid_argument);
  bh::LinePlotOptions bad_range;
  bad_range.y_range = bh::AxisRange{2.0, 1.0};
  CHECK_THROWS_AS(bh::PlotLines(out.Stem("range"), {ok}, bad_range), std::invalid_argument);
  CHECK_THROWS_AS(bh::PlotLines("/nonexistent-dir/beckon/plot", {ok}, {}), std::runtime_error);
  CHECK_THROWS_AS(bh::DrawTrajectories("/nonexistent-dir/beckon/traj", {}, {}), std::runtime_error);
}

TEST_CASE("plot: a 3 x 3 grid of panels like Fig. 9") {
  OutDir out;
  const char* rows[3] = {"Real data, GNG", "Real data, kNN", "Ideal data, GNG"};
  const char* cols[3] = {"small", "medium", "large"};
  std::vector<bh::Panel> panels;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      bh::Panel p;
      p.title =
          std::string("(") + static_cast<char>('a' + 3 * r + c) + ") " + rows[r] + ", " + cols[c];
      const double rate = 0.01 + 0.02 * (2 - r) + 0.01 * c;
      p.series = {CurveSeries("come closer", 0, rate * 2.0, r == 2),
                  CurveSeries("go away", 1, rate, false),
                  CurveSeries("stop", 2, rate * 0.7, false)};
      panels.push_back(p);
    }
  }
  bh::PanelGridOptions opt;
  opt.title = "Average error per gesture type";
  const auto files = bh::PlotPanels(out.Stem("fig9"), panels, opt);
  REQUIRE(files.size() == 2);
  Png png(files[0]);
  REQUIRE(png.ok());
  CHECK(png.width() == 3 * opt.panel_width_px);
  CHECK(png.height() > 3 * opt.panel_height_px);
  CHECK(png.At(1, 1) == bh::Rgb{255, 255, 255});
  CHECK(png.Count(bh::SeriesColor(0)) > 200);
  CheckSvg(files[1]);

  // 4 panels in 3 columns: 2 rows; per-panel legends and y ranges.
  panels.resize(4);
  bh::PanelGridOptions loose;
  loose.shared_legend = false;
  loose.share_y = false;
  loose.formats = {bh::ImageFormat::kPng};
  const auto four = bh::PlotPanels(out.Stem("grid4"), panels, loose);
  Png png4(four[0]);
  REQUIRE(png4.ok());
  CHECK(png4.width() == 3 * loose.panel_width_px);
  CHECK(png4.height() == 2 * loose.panel_height_px);
  CHECK_THROWS_AS(bh::PlotPanels(out.Stem("nopanels"), {}, loose), std::invalid_argument);
  CHECK(png4.Count(bh::kEmptyNoteColor) == 0);  // every panel has data: no note

  // A panel with nothing to draw (no series, or only missing values) says so.
  panels[1].series.clear();
  panels[2].series = {bh::Series{}};
  panels[2].series[0].y = {std::nan(""), std::nan("")};
  const auto empty = bh::PlotPanels(out.Stem("grid4_empty"), panels, loose);
  Png png_empty(empty[0]);
  REQUIRE(png_empty.ok());
  const int note = png_empty.Count(bh::kEmptyNoteColor);
  CHECK(note > 20);
  panels[2].series = panels[0].series;
  const auto one_empty = bh::PlotPanels(out.Stem("grid4_one_empty"), panels, loose);
  Png png_one(one_empty[0]);
  REQUIRE(png_one.ok());
  CHECK(png_one.Count(bh::kEmptyNoteColor) > 10);
  CHECK(png_one.Count(bh::kEmptyNoteColor) < note);  // one note, not two
}

TEST_CASE("plot: turtlesim trajectory picture like Fig. 10") {
  OutDir out;
  bh::TrajectoryScene scene;
  scene.title = "(a) come closer";
  // Trails after 5, 25 and 100 epochs, approaching the goal (3.95, 3.95, pi/4).
  scene.traces = {Line("5 epochs", {255, 255, 255}, 1.2, 0.6),
                  Line("25 epochs", {255, 236, 170}, 3.0, 2.7),
                  Line("100 epochs", {190, 255, 200}, 3.93, 3.96)};
  scene.traces[0].dashed = true;
  scene.goals = {{bh::kSpawnX + 3.95, bh::kSpawnY + 3.95, kPi / 4.0, "come closer"}};
  const auto files = bh::DrawTrajectories(out.Stem("fig10a"), scene);
  REQUIRE(files.size() == 2);
  Png png(files[0]);
  REQUIRE(png.ok());
  CHECK(png.width() == 500);
  CHECK(png.height() == 500);
  // Bottom-middle and right-middle are untouched canvas.
  CHECK(png.At(250, 490) == bh::kBackground);
  CHECK(png.At(490, 250) == bh::kBackground);
  // Halfway along the 100-epoch trace (the turtle sits at its end, not here).
  const int mx = Px(bh::kSpawnX + 3.93 * 0.5);
  const int my = Py(bh::kSpawnY + 3.96 * 0.5);
  CHECK(png.At(mx, my) != bh::kBackground);
  int brightest = 0;  // a 2 px antialiased diagonal: some pixel next to the centre is solid
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx)
      brightest = std::max<int>(brightest, png.At(mx + dx, my + dy).g);
  }
  CHECK(brightest > 200);
  // The goal glyph is drawn in its colour.
  CHECK(png.Count(scene.goals[0].color) > 20);
  CheckSvg(files[1]);
}

TEST_CASE("plot: trajectories from the simulator, with its pen trails") {
  OutDir out;
  bh::TurtleSim sim;
  bh::Pen pen;
  pen.color = {255, 255, 255};
  REQUIRE(sim.SetPen("turtle1", pen));
  const bh::MoveResult go = bh::MoveToAction(sim, "turtle1", {3.95, -3.95, -kPi / 4.0});
  REQUIRE(go.ok());

  bh::TrajectoryScene scene;
  scene.title = "(b) go away";
  scene.trails = sim.trails();
  bh::TrajectoryTrace trace;
  trace.label = "learned";
  trace.color = {255, 255, 255};
  trace.width_px = 0.5;  // the pen trail (3 px) shows under it
  trace.poses = go.path;
  scene.traces = {trace};
  scene.goals = {{go.goal_x, go.goal_y, go.goal_theta, "go away"}};
  bh::TrajectoryPlotOptions opt;
  opt.formats = {bh::ImageFormat::kPng};
  const auto files = bh::DrawTrajectories(out.Stem("sim_trails"), scene, opt);
  Png png(files[0]);
  REQUIRE(png.ok());
  CHECK(png.width() == 500);
  // The pen trail at the drive's midpoint is the pen colour (3 px wide, centre pixel solid).
  const double mx = 0.5 * (bh::kSpawnX + go.goal_x);
  const double my = 0.5 * (bh::kSpawnY + go.goal_y);
  CHECK(png.At(Px(mx), Py(my)) == bh::Rgb{255, 255, 255});
  CHECK(png.At(250, 20) == bh::kBackground);
  // A pixel well off the trail (upper left quadrant) is canvas.
  CHECK(png.At(Px(2.0), Py(8.0)) == bh::kBackground);

  // Without trails, traces and the scale the canvas is uniformly the background.
  bh::TrajectoryPlotOptions bare = opt;
  bare.axes = false;
  const auto blank = bh::DrawTrajectories(out.Stem("blank"), bh::TrajectoryScene{}, bare);
  Png empty(blank[0]);
  REQUIRE(empty.ok());
  CHECK(empty.Count(bh::kBackground) == 500 * 500);
}

TEST_CASE("plot: three trajectory panels side by side") {
  OutDir out;
  std::vector<bh::TrajectoryScene> scenes(3);
  const double goals[3][3] = {
      {3.95, 3.95, kPi / 4.0}, {3.95, -3.95, -kPi / 4.0}, {-3.95, -3.95, -3.0 * kPi / 4.0}};
  const char* names[3] = {"(a) come closer", "(b) go away", "(c) stop"};
  for (int i = 0; i < 3; ++i) {
    bh::TurtleSim sim;
    bh::Pen pen;
    pen.color = {255, 255, 255};
    pen.width_px = 2;
    REQUIRE(sim.SetPen("turtle1", pen));
    scenes[static_cast<std::size_t>(i)].title = names[i];
    const double shrink[3] = {0.45, 0.8, 1.0};
    const char* labels[3] = {"5 epochs", "25 epochs", "100 epochs"};
    const bh::Rgb shades[3] = {{200, 205, 255}, {230, 232, 255}, {255, 255, 255}};
    for (int k = 0; k < 3; ++k) {
      REQUIRE(sim.SetPen("turtle1", bh::Pen{shades[k], 2, false}));
      // Earlier epochs: shorter and rotated away from the goal bearing.
      const double skew = (2 - k) * 0.3;
      const double gx = goals[i][0] * shrink[k];
      const double gy = goals[i][1] * shrink[k];
      const bh::MoveResult r =
          bh::MoveFromSpawn(sim, "turtle1",
                            {std::cos(skew) * gx - std::sin(skew) * gy,
                             std::sin(skew) * gx + std::cos(skew) * gy, goals[i][2] + 2.0 * skew});
      REQUIRE(r.ok());
      bh::TrajectoryTrace t;
      t.label = labels[k];
      t.color = shades[k];
      t.width_px = 0.0;  // the pen trail is the line; the trace adds the turtle
      t.poses = r.path;
      t.draw_turtle = k == 2;
      scenes[static_cast<std::size_t>(i)].traces.push_back(t);
    }
    scenes[static_cast<std::size_t>(i)].trails = sim.trails();
    scenes[static_cast<std::size_t>(i)].goals = {
        {bh::kSpawnX + goals[i][0], bh::kSpawnY + goals[i][1], goals[i][2], ""}};
  }
  const auto files = bh::DrawTrajectoryPanels(out.Stem("fig10"), scenes);
  REQUIRE(files.size() == 2);
  Png png(files[0]);
  REQUIRE(png.ok());
  CHECK(png.width() == 10 + 3 * 510);
  CHECK(png.height() == 10 + 540);
  CHECK(png.At(5, 5) == bh::Rgb{255, 255, 255});               // gap
  CHECK(png.At(10 + 250, 10 + 490) == bh::kBackground);        // first canvas
  CHECK(png.At(10 + 510 + 250, 10 + 490) == bh::kBackground);  // second canvas, bottom middle
  CheckSvg(files[1]);
}

TEST_CASE("plot: a trajectory picture has a scale in turtlesim units, a whole turtle at a wall, and says why it is empty") {
  OutDir out;
  const bh::Rgb shell{92, 164, 76};  // the turtle glyph's shell
  auto turtle_at = [&](const std::string& name, double x, double y, bool axes) {
    bh::TrajectoryScene scene;
    bh::TrajectoryTrace t;
    t.color = {255, 255, 255};
    t.poses = {bh::TurtlePose{bh::kSpawnX, bh::kSpawnY, 0.0, 0.0, 0.0}, bh::TurtlePose{x, y, 0.0, 0.0, 0.0}};
    t.draw_turtle = true;
    scene.traces.push_back(t);
    bh::TrajectoryPlotOptions o;
    o.axes = axes;
    o.legend = false;
    o.formats = {bh::ImageFormat::kPng};
    return bh::DrawTrajectories(out.Stem(name), scene, o).at(0);
  };
  // The turtle at the right wall is as whole as in the middle of the world.
  const Png middle(turtle_at("middle", 8.0, 8.0, false));
  const Png wall(turtle_at("wall", bh::kWorldSize, 3.0, false));
  REQUIRE(middle.ok());
  REQUIRE(wall.ok());
  const int whole = middle.Count(shell);
  CHECK(whole > 100);
  CHECK(wall.Count(shell) >= whole * 9 / 10);
  // The scale: a tick at every unit along the bottom edge, none without axes.
  const Png scaled(turtle_at("scaled", 8.0, 8.0, true));
  REQUIRE(scaled.ok());
  int ticks = 0;
  for (int u = 1; u <= 10; ++u) {
    const int x = Px(static_cast<double>(u));
    ticks += scaled.At(x, 497) != bh::kBackground ? 1 : 0;
    CHECK(middle.At(x, 497) == bh::kBackground);
  }
  CHECK(ticks == 10);
}

TEST_CASE("plot: an empty trajectory panel carries its note") {
  OutDir out;
  bh::TrajectoryPlotOptions o;
  o.formats = {bh::ImageFormat::kPng};
  o.axes = false;
  bh::TrajectoryScene bare;
  bh::TrajectoryScene noted;
  noted.note = "no path: the learned action is still (0, 0), the start pose";
  const Png a(bh::DrawTrajectories(out.Stem("bare"), bare, o).at(0));
  const Png b(bh::DrawTrajectories(out.Stem("noted"), noted, o).at(0));
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  int differ = 0;
  for (int x = 100; x < 400; ++x) differ += b.At(x, 250 + 44) != a.At(x, 250 + 44) ? 1 : 0;
  CHECK(differ > 150);  // the note's band under the middle of the world
  CHECK(a.At(250, 294) == bh::kBackground);
}

TEST_CASE("plot: the experiment names kNN files by k and prints kNN rows without a radius") {
  const bh::TempDir dir("beckon-plot");
  bh::ExperimentOptions opt;
  opt.runs = 1;
  opt.epochs = 2;
  opt.pretrain_epochs = 1;
  opt.snapshot_epochs = {1, 2};  // the trajectory pictures need snapshots within the epochs
  const bh::Dataset data = bh::MakeIdeal(bh::LoadRecorded(bh::BundledLabanDir(), {}), {}, 1);
  const bh::ExperimentResult r = bh::RunExperiment(data, opt);
  const std::vector<std::string> files = bh::WriteExperiment(r, dir.Path("o"));
  for (const char* k : {"k1", "k3", "k5"}) {
    CAPTURE(k);
    CHECK(fs::exists(dir.Path(std::string("o/trajectories_knn_") + k + ".png")));
  }
  CHECK_FALSE(fs::exists(dir.Path("o/trajectories_knn_small.png")));
  CHECK(files.size() > 6);
  const std::string table = bh::FormatTable(r);
  CHECK(table.find("kNN k=1      -  ") != std::string::npos);
  CHECK(table.find("kNN k=1      small") == std::string::npos);
  CHECK(table.find("GNG small    small") != std::string::npos);
}
