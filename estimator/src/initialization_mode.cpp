#include "ssf/estimator/initialization_mode.h"

namespace ssf {

std::optional<InitializationMode> parseInitializationMode(const std::string& text) {
  if (text == "static") return InitializationMode::kStatic;
  if (text == "dynamic") return InitializationMode::kDynamic;
  if (text == "auto") return InitializationMode::kAuto;
  return std::nullopt;
}

std::string toString(InitializationMode mode) {
  switch (mode) {
    case InitializationMode::kStatic: return "static";
    case InitializationMode::kDynamic: return "dynamic";
    case InitializationMode::kAuto: return "auto";
  }
  return "static";
}

}  // namespace ssf
