#pragma once
// `ssf inspect --decode`: opens every listed image, as a run would, so a truncated
// PNG or one of the wrong size is found before hours of work rather than at its frame.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "ssf/datasets/sequence.h"

namespace ssf::cli {

struct DecodeReport {
  std::size_t images = 0;               ///< opened, over every camera
  std::size_t textureless = 0;          ///< decoded but blank (ssf/experiment/texture_check.h)
  std::vector<std::string> problems;    ///< "FILE: why" per unreadable or mis-sized image
};

/// Decodes every image of every camera; `progress` gets (done, total) and may be empty.
DecodeReport decodeAllImages(const Sequence& sequence, const std::function<void(std::size_t, std::size_t)>& progress);

}  // namespace ssf::cli
