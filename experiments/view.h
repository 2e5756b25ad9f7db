// A 3-D view of one run folder as a self-contained web page (DIR/view.html):
// the hand's link geometry (URDF collision primitives; meshes as their convex
// hulls) posed per sample by forward kinematics of the run's own model (its
// config.yaml) at the joint columns of trajectory.csv, the objects of the
// config, and contact points with normal-force arrows (trajectory kind: the
// <pair>_fn_N columns; grasp kind: contacts.csv, in the object frame; tendon
// kind: the phalanx forces and tendon_grasp.json's cylinder; plan kind: one
// frame per ranked grasp of grasps.csv; kind pipeline: its plan/execute/rank_1,
// else its plan/). three.js (Debian
// libjs-three, r111) and its OrbitControls are inlined: the page needs no
// network. The page template is experiments/view_template.html.
#pragma once
#include <stdexcept>
#include <string>

namespace handsim {

/// A run folder that cannot be viewed: the message names the file (and line).
struct ViewError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ViewOptions {
  double force_scale_m_per_N = 0;  ///< arrow length per newton; 0: the peak force draws 40 mm
  int max_frames = 1500;           ///< samples kept (evenly spaced, the peak-force sample always kept)
  std::string three_js_dir;        ///< folder with three.min.js and examples/js/; "" = built-in default
};

/// What writeRunView wrote.
struct ViewSummary {
  std::string html_path;
  std::string kind;
  int frames = 0, links = 0, objects = 0;
  double peak_fn_N = 0, peak_time_s = 0;  ///< largest |normal force| of any contact, and when
  double force_scale_m_per_N = 0;
};

/// Writes run_dir/view.html. Throws ViewError naming the file on a missing or
/// malformed run folder (no config.yaml, no trajectory.csv, a bad row, a
/// missing joint column, no three.js) and ConfigError from the config loader.
ViewSummary writeRunView(const std::string& run_dir, const ViewOptions& options = {});

/// Renders a view.html with headless Chromium to a PNG of width x height pixels;
/// `fragment` picks what the page shows (e.g. "t=0.1", "t=1&dir=1,0,1"). Throws
/// ViewError when Chromium is missing or fails.
void screenshotView(const std::string& html_path, const std::string& fragment, const std::string& png_path,
                    int width_px = 1024, int height_px = 768);

/// Renders frames of a view.html (evenly spaced in time) with headless Chromium
/// and encodes them with ffmpeg into an H.264 MP4 of duration_s seconds.
/// Throws ViewError when Chromium or ffmpeg is missing or fails.
void recordViewMp4(const std::string& html_path, const std::string& mp4_path, int frames, double duration_s = 6,
                   int width_px = 1024, int height_px = 768);

}  // namespace handsim
