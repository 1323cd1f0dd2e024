#include "inspect_decode.h"

#include "ssf/datasets/image_view.h"
#include "ssf/core/input_error.h"
#include "ssf/experiment/texture_check.h"

namespace ssf::cli {

DecodeReport decodeAllImages(const Sequence& sequence, const std::function<void(std::size_t, std::size_t)>& progress) {
  std::size_t total = 0;
  for (const CameraStream& camera : sequence.cameras) total += camera.frames.size();
  DecodeReport report;
  for (const CameraStream& camera : sequence.cameras) {
    for (std::size_t i = 0; i < camera.frames.size(); ++i) {
      try {
        // loadImage refuses what a run would refuse: undecodable, or not the calibrated size.
        if (experiment::lacksTexture(imageFromMat(camera.loadImage(i)))) ++report.textureless;
      } catch (const InputError& e) {
        report.problems.push_back(e.what());
      }
      ++report.images;
      if (progress) progress(report.images, total);
    }
  }
  return report;
}

}  // namespace ssf::cli
