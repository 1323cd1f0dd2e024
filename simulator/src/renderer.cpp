#include "ssf/simulator/renderer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "ssf/simulator/random.h"

namespace ssf::simulator {
namespace {

const Eigen::Vector3d kLuma(0.299, 0.587, 0.114);

void checkOptions(const RenderOptions& o) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("RenderOptions: ") + what);
  };
  require(o.supersampling >= 1 && o.supersampling <= 8, "supersampling must be in [1, 8]");
  require(o.max_distance_m > 0.0, "max_distance_m must be > 0");
  require(o.light_dir_W.norm() > 0.0, "light_dir_W must be non-zero");
  require(o.ambient >= 0.0 && o.diffuse >= 0.0, "ambient and diffuse must be >= 0");
  require(o.haze_distance_m >= 0.0, "haze_distance_m must be >= 0");
  require(o.exposure > 0.0, "exposure must be > 0");
  require(o.exposure_variation >= 0.0 && o.exposure_variation <= 0.9, "exposure_variation must be in [0, 0.9]");
  require(o.exposure_period_s > 0.0, "exposure_period_s must be > 0");
  require(o.gamma > 0.0, "gamma must be > 0");
  require(o.pixel_noise_std >= 0.0, "pixel_noise_std must be >= 0");
  require(o.threads >= 0 && o.threads <= 256, "threads must be in [0, 256]");
}

void storeUnit(const Eigen::Vector3d& bearing, float* out) {
  const Eigen::Vector3d d = bearing.normalized();
  out[0] = static_cast<float>(d.x());
  out[1] = static_cast<float>(d.y());
  out[2] = static_cast<float>(d.z());
}

/// Approximately standard normal from a 64-bit hash (sum of four 16-bit uniforms).
double hashNormal(std::uint64_t h) {
  double s = 0.0;
  for (int k = 0; k < 4; ++k) s += static_cast<double>((h >> (16 * k)) & 0xFFFF) / 65536.0;
  return (s - 2.0) * 1.7320508075688772;
}

/// Runs rows(begin, end) over [0, height) on `threads` threads. Rows are handed out in
/// small blocks from a shared counter, so sky rows (cheap) and road rows (expensive) even
/// out; each row is written by exactly one thread.
template <typename RowRange>
void forEachRowBlock(int height, int threads, const RowRange& rows) {
  const int workers = std::min(threads, height);
  if (workers <= 1) {
    rows(0, height);
    return;
  }
  const int block = std::max(1, height / (8 * workers));
  std::atomic<int> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  auto work = [&] {
    try {
      for (int begin = next.fetch_add(block); begin < height; begin = next.fetch_add(block)) {
        rows(begin, std::min(height, begin + block));
      }
    } catch (...) {  // rethrown on the calling thread (an escaping exception would terminate)
      next = height;
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();  // the calling thread is one of the workers
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace

int effectiveRenderThreads(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

Renderer::Renderer(const World& world, const CameraModel& camera, const RenderOptions& options)
    : world_(world), camera_(camera), options_(options) {
  checkOptions(options_);
  light_dir_ = options_.light_dir_W.normalized();
  exposure_phase_ = kTwoPi * hashToUnit(options_.seed, 17, 3);
  const CameraIntrinsics& k = camera_.intrinsics();
  if (k.width <= 0 || k.height <= 0) throw std::invalid_argument("Renderer: camera size must be positive");
  const int S = options_.supersampling;
  footprint_per_m_ = 1.0 / (std::max(k.fx, k.fy) * S);
  rays_.resize(static_cast<std::size_t>(k.width) * k.height * S * S * 3);
  std::size_t r = 0;
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      for (int sy = 0; sy < S; ++sy) {
        for (int sx = 0; sx < S; ++sx, r += 3) {
          const Eigen::Vector2d uv(x - 0.5 + (sx + 0.5) / S, y - 0.5 + (sy + 0.5) / S);
          storeUnit(camera_.unproject(uv), &rays_[r]);
        }
      }
    }
  }
  for (const Material& m : world_.materials()) tint_luma_.push_back(kLuma.dot(m.tint));
}

double Renderer::gainAt(double t_s) const {
  return options_.exposure *
         (1.0 + options_.exposure_variation * std::sin(kTwoPi * t_s / options_.exposure_period_s + exposure_phase_));
}

double Renderer::sky(const Eigen::Vector3d& dir) const {
  return options_.sky_horizon + (options_.sky_zenith - options_.sky_horizon) * std::max(0.0, dir.z());
}

Eigen::Vector3d Renderer::shadeHit(const RayHit& hit, const Eigen::Vector3d& dir, double footprint_per_m,
                                   bool color) const {
  const double cos_view = std::abs(hit.normal_W.dot(dir));
  const double footprint = hit.distance * footprint_per_m / std::max(cos_view, 0.25);
  const Material& material = world_.materials()[static_cast<std::size_t>(hit.material)];
  const double albedo = evaluateTexture(material, hit.uv.x(), hit.uv.y(), footprint);
  const double light = options_.ambient + options_.diffuse * std::max(0.0, hit.normal_W.dot(light_dir_));
  Eigen::Vector3d radiance = color ? Eigen::Vector3d(albedo * light * material.tint)
                                   : Eigen::Vector3d::Constant(albedo * light *
                                                               tint_luma_[static_cast<std::size_t>(hit.material)]);
  if (options_.haze_distance_m > 0.0) {
    const double keep = std::exp(-hit.distance / options_.haze_distance_m);
    radiance = keep * radiance + (1.0 - keep) * Eigen::Vector3d::Constant(options_.sky_horizon);
  }
  return radiance;
}

cv::Mat Renderer::render(const SE3& T_W_C, double t_s, std::uint64_t frame_index, bool color) const {
  const CameraIntrinsics& k = camera_.intrinsics();
  const double gain = gainAt(t_s);
  const std::uint64_t noise_seed = mix64(options_.seed ^ mix64(frame_index + 0x5EEDULL));
  cv::Mat image(k.height, k.width, color ? CV_8UC3 : CV_8UC1);
  forEachRowBlock(k.height, effectiveRenderThreads(options_.threads), [&](int begin, int end) {
    renderRows(T_W_C, gain, noise_seed, color, begin, end, image);
  });
  return image;
}

void Renderer::renderRows(const SE3& T_W_C, double gain, std::uint64_t noise_seed, bool color, int row_begin,
                          int row_end, cv::Mat& image) const {
  const CameraIntrinsics& k = camera_.intrinsics();
  const int S = options_.supersampling;
  const int rays_per_pixel = S * S;
  const Eigen::Matrix3d R = T_W_C.rotationMatrix();
  const Eigen::Vector3d origin = T_W_C.translation();
  const double inv_gamma = 1.0 / options_.gamma;
  std::vector<std::optional<RayHit>> hits(static_cast<std::size_t>(rays_per_pixel));
  std::vector<Eigen::Vector3d> dirs(static_cast<std::size_t>(rays_per_pixel));
  for (int y = row_begin; y < row_end; ++y) {
    auto* row = image.ptr<std::uint8_t>(y);
    for (int x = 0; x < k.width; ++x) {
      const std::size_t pixel = static_cast<std::size_t>(y) * k.width + x;
      const float* ray = &rays_[pixel * rays_per_pixel * 3];
      double sub_footprint = 0.0;
      bool one_surface = true;
      for (int s = 0; s < rays_per_pixel; ++s, ray += 3) {
        const Eigen::Vector3d d_C(ray[0], ray[1], ray[2]);
        dirs[s] = R * d_C;
        sub_footprint += footprint_per_m_ / d_C.z();
        hits[s] = world_.intersect(origin, dirs[s], options_.max_distance_m);
        one_surface = one_surface && hits[s] && hits[s]->primitive == hits[0]->primitive &&
                      hits[s]->normal_W == hits[0]->normal_W;
      }
      sub_footprint /= rays_per_pixel;
      Eigen::Vector3d radiance = Eigen::Vector3d::Zero();
      if (one_surface) {
        // All sub-rays on one face: the texture is band-limited to the whole pixel anyway,
        // so shade once at the mean hit (supersampling matters at silhouettes only).
        RayHit mean = *hits[0];
        Eigen::Vector3d mean_dir = dirs[0];
        for (int s = 1; s < rays_per_pixel; ++s) {
          mean.uv += hits[s]->uv;
          mean.distance += hits[s]->distance;
          mean_dir += dirs[s];
        }
        mean.uv /= rays_per_pixel;
        mean.distance /= rays_per_pixel;
        radiance = shadeHit(mean, mean_dir.normalized(), S * sub_footprint, color);
      } else {
        for (int s = 0; s < rays_per_pixel; ++s) {
          radiance += hits[s] ? shadeHit(*hits[s], dirs[s], sub_footprint, color)
                              : Eigen::Vector3d::Constant(sky(dirs[s]));
        }
        radiance /= rays_per_pixel;
      }
      const std::uint64_t h = mix64(noise_seed + pixel);
      const double noise = options_.pixel_noise_std * hashNormal(h);
      auto toDn = [&](double value) {
        const double dn = 255.0 * std::pow(std::clamp(gain * value, 0.0, 1.0), inv_gamma) + noise;
        return static_cast<std::uint8_t>(std::clamp(std::lround(dn), 0L, 255L));
      };
      if (color) {
        row[3 * x + 0] = toDn(radiance.z());  // OpenCV stores BGR
        row[3 * x + 1] = toDn(radiance.y());
        row[3 * x + 2] = toDn(radiance.x());
      } else {
        row[x] = toDn(radiance.x());
      }
    }
  }
}

cv::Mat Renderer::renderDepth(const SE3& T_W_C) const {
  const CameraIntrinsics& k = camera_.intrinsics();
  const Eigen::Matrix3d R = T_W_C.rotationMatrix();
  const Eigen::Vector3d origin = T_W_C.translation();
  cv::Mat depth(k.height, k.width, CV_64F, cv::Scalar(0.0));
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      // The bearing in double (not the float table) so depths are exact.
      const Eigen::Vector3d d_C = camera_.unproject(Eigen::Vector2d(x, y)).normalized();
      const auto hit = world_.intersect(origin, R * d_C, options_.max_distance_m);
      if (hit) depth.at<double>(y, x) = hit->distance * d_C.z();
    }
  }
  return depth;
}

}  // namespace ssf::simulator
