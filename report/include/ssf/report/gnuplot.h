#pragma once
// Renders plots to PNG with gnuplot, run as a subprocess on a script file (no shell),
// with its exit status checked. Prefers the pngcairo terminal, falls back to png (libgd).
#include <filesystem>
#include <string>

#include "ssf/report/plot.h"

namespace ssf::report {

struct GnuplotOptions {
  std::string executable = "gnuplot";  ///< a name looked up in PATH, or a path
  int width_px = 960;                  ///< [px] image width
  int height_px = 600;                 ///< [px] image height
  int font_size_pt = 11;               ///< [pt]
  int panel_width_px = 680;            ///< [px] per panel of a PanelPlot
  int panel_height_px = 460;           ///< [px] per row of panels
};

class GnuplotRenderer {
 public:
  /// Probes the executable and its terminals once.
  explicit GnuplotRenderer(GnuplotOptions options = {});

  bool available() const { return !terminal_.empty(); }
  /// Why it is not available ("gnuplot not found in PATH ..."), empty when it is.
  const std::string& unavailableReason() const { return reason_; }
  /// "pngcairo" or "png"; empty when unavailable.
  const std::string& terminal() const { return terminal_; }

  /// Writes the data and script into `work_dir` (created) and renders `png_path`.
  /// Throws std::runtime_error with gnuplot's messages when it fails or is unavailable.
  void render(const Plot& plot, const std::filesystem::path& png_path, const std::filesystem::path& work_dir) const;

  /// The gnuplot script render() would run (for tests and debugging); data files are
  /// referred to under `work_dir`.
  std::string script(const Plot& plot, const std::filesystem::path& png_path,
                     const std::filesystem::path& work_dir) const;

 private:
  GnuplotOptions options_;
  std::string executable_path_;
  std::string terminal_;
  std::string reason_;
};

}  // namespace ssf::report
