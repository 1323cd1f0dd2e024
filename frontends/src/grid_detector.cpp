#include "ssf/frontends/grid_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <tuple>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace ssf {
namespace {

struct Candidate {
  cv::Point2f uv;
  float response = 0.0f;
  int cell = 0;
};

bool stronger(const Candidate& a, const Candidate& b) {
  // Ties broken by position so the order never depends on how candidates were found.
  return std::make_tuple(-a.response, a.uv.y, a.uv.x) < std::make_tuple(-b.response, b.uv.y, b.uv.x);
}

constexpr int kDiscShift = 4;  // fractional bits of the disc's centre and radius
constexpr int kDiscScale = 1 << kDiscShift;

// A row of pixels cv::circle clears, relative to the whole pixel of the disc's centre.
struct DiscRun {
  int dy, x0, x1;
};

// The discs cv::circle draws, as row runs per sub-pixel offset of the centre (built once
// from cv::circle itself). Its rasterization is integer arithmetic, so moving the centre
// by whole pixels moves the same pixels as long as the image border clips nothing.
class DiscStencils {
 public:
  /// Half the edge of the square the stencils cover [px].
  int reach() const { return reach_; }

  const std::vector<DiscRun>& runs(int r16, int fx, int fy) {
    if (r16 != r16_) {
      r16_ = r16;
      reach_ = r16 / kDiscScale + 3;
      for (auto& s : stencils_) s.clear();
      built_.fill(false);
    }
    const int k = fy * kDiscScale + fx;
    if (!built_[k]) build(fx, fy, stencils_[k]);
    built_[k] = true;
    return stencils_[k];
  }

 private:
  void build(int fx, int fy, std::vector<DiscRun>& runs) const {
    const int side = 2 * reach_ + 1;
    cv::Mat scratch(side, side, CV_8UC1, cv::Scalar(255));
    cv::circle(scratch, cv::Point(reach_ * kDiscScale + fx, reach_ * kDiscScale + fy), r16_, cv::Scalar(0), cv::FILLED,
               cv::LINE_8, kDiscShift);
    for (int y = 0; y < side; ++y) {
      const unsigned char* row = scratch.ptr<unsigned char>(y);
      for (int x = 0; x < side; ++x) {
        if (row[x] != 0) continue;
        const int x0 = x;
        while (x + 1 < side && row[x + 1] == 0) ++x;
        runs.push_back({y - reach_, x0 - reach_, x - reach_});
      }
    }
  }

  int r16_ = -1;
  int reach_ = 0;
  std::array<std::vector<DiscRun>, kDiscScale * kDiscScale> stencils_;
  std::array<bool, kDiscScale * kDiscScale> built_{};
};

// Keeps the strongest `keep` candidates of one cell (the others could only be used if
// many of these were blocked by neighbours) and appends them to `out`.
void keepStrongest(std::vector<Candidate>& cell_candidates, std::size_t keep, std::vector<Candidate>& out) {
  if (cell_candidates.size() > keep) {
    std::partial_sort(cell_candidates.begin(), cell_candidates.begin() + static_cast<std::ptrdiff_t>(keep),
                      cell_candidates.end(), stronger);
    cell_candidates.resize(keep);
  }
  out.insert(out.end(), cell_candidates.begin(), cell_candidates.end());
}

// Shi-Tomasi corners of the cells crossed by `run` (a horizontal run of cells that need
// features), as cv::goodFeaturesToTrack picks them per cell: 3x3 local maxima of the
// minimum eigenvalue above gftt_quality times the cell's best, where the mask allows.
// One eigenvalue map per run instead of one call per cell keeps the cost per pixel.
void gfttRun(const cv::Mat& gray, const cv::Mat& mask, const cv::Rect& run, const std::vector<cv::Rect>& cells,
             const std::vector<int>& cell_ids, const std::vector<int>& keep, const KltOptions& options,
             std::vector<Candidate>& out) {
  // One pixel of margin for the 3x3 maximum test; the eigenvalue filters read the
  // pixels around the ROI from the parent image.
  const cv::Rect area = cv::Rect(run.x - 1, run.y - 1, run.width + 2, run.height + 2) & cv::Rect(0, 0, gray.cols, gray.rows);
  cv::Mat eig;
  cv::cornerMinEigenVal(gray(area), eig, options.gftt_block_size, 3);
  std::vector<Candidate> cell_candidates;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const cv::Rect& cell = cells[i];
    float best = 0.0f;
    for (int y = cell.y; y < cell.y + cell.height; ++y) {
      const float* e = eig.ptr<float>(y - area.y) - area.x;
      const unsigned char* m = mask.ptr<unsigned char>(y);
      for (int x = cell.x; x < cell.x + cell.width; ++x) {
        if (m[x] != 0) best = std::max(best, e[x]);
      }
    }
    if (best <= 0.0f) continue;
    const float threshold = static_cast<float>(options.gftt_quality) * best;
    cell_candidates.clear();
    for (int y = cell.y; y < cell.y + cell.height; ++y) {
      const int ey = y - area.y;
      const unsigned char* m = mask.ptr<unsigned char>(y);
      for (int x = cell.x; x < cell.x + cell.width; ++x) {
        const int ex = x - area.x;
        const float v = eig.at<float>(ey, ex);
        if (m[x] == 0 || v < threshold) continue;
        bool is_max = true;
        for (int dy = -1; dy <= 1 && is_max; ++dy) {
          const int ny = ey + dy;
          if (ny < 0 || ny >= eig.rows) continue;
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = ex + dx;
            if (nx < 0 || nx >= eig.cols || (dx == 0 && dy == 0)) continue;
            if (eig.at<float>(ny, nx) > v) {
              is_max = false;
              break;
            }
          }
        }
        if (is_max) cell_candidates.push_back({cv::Point2f(static_cast<float>(x), static_cast<float>(y)), v, cell_ids[i]});
      }
    }
    keepStrongest(cell_candidates, static_cast<std::size_t>(keep[i]), out);
  }
}

// FAST-9 corners (non-maximum suppressed) of the cells crossed by `run`, strongest
// response first, where the mask allows.
void fastRun(const cv::Mat& gray, const cv::Mat& mask, const DetectionGrid& grid, const cv::Rect& run,
             const std::vector<cv::Rect>& cells,
             const std::vector<int>& cell_ids, const std::vector<int>& keep, const KltOptions& options,
             std::vector<Candidate>& out) {
  // FAST needs a 3 px ring around each pixel: search a padded window.
  constexpr int kRing = 3;
  const cv::Rect padded = cv::Rect(run.x - kRing, run.y - kRing, run.width + 2 * kRing, run.height + 2 * kRing) &
                          cv::Rect(0, 0, gray.cols, gray.rows);
  std::vector<cv::KeyPoint> keypoints;
  cv::FAST(gray(padded), keypoints, options.fast_threshold, /*nonmaxSuppression=*/true);
  std::vector<std::vector<Candidate>> per_cell(cells.size());
  for (const cv::KeyPoint& k : keypoints) {
    const int x = static_cast<int>(k.pt.x) + padded.x;
    const int y = static_cast<int>(k.pt.y) + padded.y;
    if (!run.contains(cv::Point(x, y)) || mask.at<unsigned char>(y, x) == 0) continue;
    // The run's cells are consecutive in the row.
    const int i = grid.cellOf(cv::Point2f(static_cast<float>(x), static_cast<float>(y))) - cell_ids.front();
    if (i < 0 || i >= static_cast<int>(cells.size())) continue;
    per_cell[static_cast<std::size_t>(i)].push_back(
        {cv::Point2f(static_cast<float>(x), static_cast<float>(y)), k.response, cell_ids[static_cast<std::size_t>(i)]});
  }
  for (std::size_t i = 0; i < cells.size(); ++i) keepStrongest(per_cell[i], static_cast<std::size_t>(keep[i]), out);
}

}  // namespace

void clearDisc(cv::Mat& mask, const cv::Point2f& p, double radius) {
  const int cx16 = static_cast<int>(std::lround(p.x * kDiscScale));
  const int cy16 = static_cast<int>(std::lround(p.y * kDiscScale));
  const int r16 = static_cast<int>(std::lround(radius * kDiscScale));
  // cv::circle costs half of the detection; copying its stencils keeps its pixels.
  thread_local DiscStencils stencils;
  const std::vector<DiscRun>& runs = stencils.runs(r16, cx16 & (kDiscScale - 1), cy16 & (kDiscScale - 1));
  const int x = cx16 >> kDiscShift, y = cy16 >> kDiscShift, reach = stencils.reach();
  if (x - reach < 0 || y - reach < 0 || x + reach >= mask.cols || y + reach >= mask.rows) {
    cv::circle(mask, cv::Point(cx16, cy16), r16, cv::Scalar(0), cv::FILLED, cv::LINE_8, kDiscShift);  // clipped
    return;
  }
  for (const DiscRun& run : runs) {
    std::memset(mask.ptr<unsigned char>(y + run.dy) + x + run.x0, 0, static_cast<std::size_t>(run.x1 - run.x0 + 1));
  }
}

DetectionGrid::DetectionGrid(int width, int height, const KltOptions& options)
    : cols((width + options.cell_size_px - 1) / options.cell_size_px),
      rows((height + options.cell_size_px - 1) / options.cell_size_px),
      cell_size_px(options.cell_size_px) {
  const int cells = std::max(1, cols * rows);
  per_cell = std::max(1, (options.max_features + cells - 1) / cells);
}

int DetectionGrid::cellOf(const cv::Point2f& p) const {
  const int c = std::clamp(static_cast<int>(std::floor(p.x / static_cast<float>(cell_size_px))), 0, cols - 1);
  const int r = std::clamp(static_cast<int>(std::floor(p.y / static_cast<float>(cell_size_px))), 0, rows - 1);
  return r * cols + c;
}

std::vector<cv::Point2f> detectGridCorners(const cv::Mat& gray, const std::vector<cv::Point2f>& existing, int budget,
                                           const KltOptions& options) {
  std::vector<cv::Point2f> accepted;
  if (budget <= 0 || gray.empty()) return accepted;
  const DetectionGrid grid(gray.cols, gray.rows, options);
  const cv::Rect inner(options.border_px, options.border_px, gray.cols - 2 * options.border_px,
                       gray.rows - 2 * options.border_px);
  if (inner.width <= 0 || inner.height <= 0) return accepted;

  // Mask: 255 where a new corner may go; discs around existing features are cleared.
  cv::Mat mask(gray.size(), CV_8UC1, cv::Scalar(0));
  mask(inner).setTo(cv::Scalar(255));
  std::vector<int> room(static_cast<std::size_t>(grid.cellCount()), grid.per_cell);
  for (const cv::Point2f& p : existing) {
    clearDisc(mask, p, options.min_distance_px);
    --room[static_cast<std::size_t>(grid.cellOf(p))];
  }

  // Candidates only from cells that lack features, searched in horizontal runs of such
  // cells. A few spare candidates per cell: the strongest may fall in the disc of a
  // corner kept in a neighbouring cell.
  constexpr int kSpare = 4;
  std::vector<Candidate> candidates;
  for (int r = 0; r < grid.rows; ++r) {
    int c = 0;
    while (c < grid.cols) {
      std::vector<cv::Rect> cells;
      std::vector<int> cell_ids, keep;
      cv::Rect run;
      for (; c < grid.cols; ++c) {
        const int cell = r * grid.cols + c;
        const int need = room[static_cast<std::size_t>(cell)];
        const cv::Rect rect =
            cv::Rect(c * grid.cell_size_px, r * grid.cell_size_px, grid.cell_size_px, grid.cell_size_px) & inner;
        if (need <= 0 || rect.width < 3 || rect.height < 3) {
          if (!cells.empty()) break;  // the run ends here
          continue;
        }
        run = cells.empty() ? rect : (run | rect);
        cells.push_back(rect);
        cell_ids.push_back(cell);
        keep.push_back(2 * need + kSpare);
      }
      if (cells.empty()) continue;
      if (options.detector == CornerDetector::kGftt) {
        gfttRun(gray, mask, run, cells, cell_ids, keep, options, candidates);
      } else {
        fastRun(gray, mask, grid, run, cells, cell_ids, keep, options, candidates);
      }
    }
  }
  std::sort(candidates.begin(), candidates.end(), stronger);

  // Greedy: a candidate is kept when its cell still has room and the mask allows it;
  // each kept corner clears its own disc so neighbours (also across cell borders) stay apart.
  for (const Candidate& candidate : candidates) {
    if (static_cast<int>(accepted.size()) >= budget) break;
    int& cell_room = room[static_cast<std::size_t>(candidate.cell)];
    if (cell_room <= 0) continue;
    const int x = static_cast<int>(std::lround(candidate.uv.x));
    const int y = static_cast<int>(std::lround(candidate.uv.y));
    if (mask.at<unsigned char>(y, x) == 0) continue;
    accepted.push_back(candidate.uv);
    --cell_room;
    clearDisc(mask, candidate.uv, options.min_distance_px);
  }
  return accepted;
}

}  // namespace ssf
