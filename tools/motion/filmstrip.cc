// Filmstrip thumbnails with cairo (filmstrip.h).
#include "filmstrip.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "motion/kinematics.h"

namespace motion::cli {
namespace {

// The two world axes a view projects onto (screen x, screen y up).
void view_axes(FilmstripView view, int* ax, int* ay) {
  switch (view) {
    case FilmstripView::kFront: *ax = 0, *ay = 1; return;
    case FilmstripView::kSide: *ax = 2, *ay = 1; return;
    case FilmstripView::kTop: *ax = 0, *ay = 2; return;
  }
}

Status check_options(const Clip& clip, const FilmstripOptions& o) {
  if (clip.frames < 1 || clip.skeleton.node_count() < 1)
    return Status(ErrorCode::kInvalidArgument, "the clip has no frames");
  if (o.poses < 1 || o.poses > kMaxFilmstripPoses)
    return Status(ErrorCode::kInvalidArgument, "poses must be 1.." + std::to_string(kMaxFilmstripPoses));
  if (o.width < kMinFilmstripPixels || o.width > kMaxFilmstripPixels || o.height < kMinFilmstripPixels ||
      o.height > kMaxFilmstripPixels)
    return Status(ErrorCode::kInvalidArgument, "width and height must be " + std::to_string(kMinFilmstripPixels) +
                                                   ".." + std::to_string(kMaxFilmstripPixels));
  if (o.width / o.poses < 4) return Status(ErrorCode::kInvalidArgument, "width must give each pose at least 4 pixels");
  return Status();
}

cairo_status_t append_png(void* closure, const unsigned char* data, unsigned int length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(closure);
  out->insert(out->end(), data, data + length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

bool parse_filmstrip_view(const std::string& name, FilmstripView* out) {
  if (name == "front") *out = FilmstripView::kFront;
  else if (name == "side") *out = FilmstripView::kSide;
  else if (name == "top") *out = FilmstripView::kTop;
  else return false;
  return true;
}

StatusOr<std::vector<std::uint8_t>> draw_filmstrip(const Clip& clip, const FilmstripOptions& o,
                                                   std::vector<DrawnJoint>* drawn) {
  Status ok = check_options(clip, o);
  if (!ok.ok()) return ok;
  int ax = 0;
  int ay = 1;
  view_axes(o.view, &ax, &ay);
  const int nodes = clip.skeleton.node_count();
  // The poses' frames, evenly spaced from the first to the last.
  std::vector<int> frames;
  for (int i = 0; i < o.poses; ++i)
    frames.push_back(o.poses == 1 ? 0 : static_cast<int>(std::lround(double(i) * (clip.frames - 1) / (o.poses - 1))));
  std::vector<std::vector<Eigen::Vector3d>> poses;
  for (int f : frames) poses.push_back(world_positions(clip, f));
  // One scale for every pose: the largest extent of a pose about its own centre.
  double half_w = 0.0;
  double lo_y = std::numeric_limits<double>::max();
  double hi_y = std::numeric_limits<double>::lowest();
  std::vector<double> centre_x;
  for (const auto& p : poses) {
    double lo = std::numeric_limits<double>::max();
    double hi = std::numeric_limits<double>::lowest();
    for (const auto& v : p) lo = std::min(lo, v[ax]), hi = std::max(hi, v[ax]);
    for (const auto& v : p) lo_y = std::min(lo_y, v[ay]), hi_y = std::max(hi_y, v[ay]);
    centre_x.push_back((lo + hi) / 2);
    for (const auto& v : p) half_w = std::max(half_w, std::abs(v[ax] - centre_x.back()));
  }
  const double cell = double(o.width) / o.poses;
  const double margin = 0.08;
  const double span_x = std::max(2 * half_w, 1e-9);
  const double span_y = std::max(hi_y - lo_y, 1e-9);
  const double scale = std::min(cell * (1 - 2 * margin) / span_x, o.height * (1 - 2 * margin) / span_y);
  const double mid_y = (lo_y + hi_y) / 2;

  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, o.width, o.height), cairo_surface_destroy);
  std::unique_ptr<cairo_t, void (*)(cairo_t*)> cr(cairo_create(surface.get()), cairo_destroy);
  cairo_t* c = cr.get();
  cairo_set_source_rgb(c, 1, 1, 1);
  cairo_paint(c);
  const double line = std::max(1.0, o.height / 80.0);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double cx = (double(i) + 0.5) * cell;
    auto px = [&](const Eigen::Vector3d& v) { return cx + (v[ax] - centre_x[i]) * scale; };
    auto py = [&](const Eigen::Vector3d& v) { return o.height / 2.0 - (v[ay] - mid_y) * scale; };
    if (i > 0) {  // a faint rule between cells
      cairo_set_source_rgb(c, 0.85, 0.85, 0.85);
      cairo_set_line_width(c, 1);
      cairo_move_to(c, std::floor(double(i) * cell) + 0.5, 0);
      cairo_line_to(c, std::floor(double(i) * cell) + 0.5, o.height);
      cairo_stroke(c);
    }
    cairo_set_source_rgb(c, 0.15, 0.3, 0.6);
    cairo_set_line_width(c, line);
    cairo_set_line_cap(c, CAIRO_LINE_CAP_ROUND);
    for (int n = 0; n < nodes; ++n) {
      const int parent = clip.skeleton.nodes[static_cast<std::size_t>(n)].parent;
      if (parent < 0) continue;
      cairo_move_to(c, px(poses[i][static_cast<std::size_t>(parent)]), py(poses[i][static_cast<std::size_t>(parent)]));
      cairo_line_to(c, px(poses[i][static_cast<std::size_t>(n)]), py(poses[i][static_cast<std::size_t>(n)]));
    }
    cairo_stroke(c);
    cairo_set_source_rgb(c, 0.8, 0.2, 0.1);
    for (int n = 0; n < nodes; ++n) {
      const Eigen::Vector3d& v = poses[i][static_cast<std::size_t>(n)];
      cairo_arc(c, px(v), py(v), line * 1.2, 0, 2 * M_PI);
      cairo_fill(c);
      if (drawn) drawn->push_back({static_cast<int>(i), frames[i], n, px(v), py(v)});
    }
  }
  cairo_surface_flush(surface.get());
  std::vector<std::uint8_t> png;
  if (cairo_surface_write_to_png_stream(surface.get(), append_png, &png) != CAIRO_STATUS_SUCCESS)
    return Status(ErrorCode::kIo, "cairo could not write the PNG");
  return png;
}

}  // namespace motion::cli
