#pragma once
// How an estimator starts itself when not given a known state: static (wait for rest,
// static_initializer.h), dynamic (while moving, from tracks and the IMU,
// dynamic_initializer.h), auto (static at rest, else dynamic).
#include <optional>
#include <string>

namespace ssf {

enum class InitializationMode { kStatic, kDynamic, kAuto };

/// "static" | "dynamic" | "auto"; nullopt for anything else.
std::optional<InitializationMode> parseInitializationMode(const std::string& text);
std::string toString(InitializationMode mode);

inline bool triesStatic(InitializationMode mode) { return mode != InitializationMode::kDynamic; }
inline bool triesDynamic(InitializationMode mode) { return mode != InitializationMode::kStatic; }

}  // namespace ssf
