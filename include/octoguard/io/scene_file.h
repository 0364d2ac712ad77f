// Scene files (JSON, SI units; docs/formats.md): the reader that turns a
// file into the kernel's Scene (octoguard/core/scene.h).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "octoguard/core/result.h"
#include "octoguard/core/scene.h"

namespace octoguard {

/// The largest scene or case file (docs/formats.md, "Limits").
inline constexpr std::size_t kMaxDocumentBytes = std::size_t{16} << 20;

/// Parses and validates a scene. Errors name the file, the JSON path, the line
/// and what was expected.
Result<Scene> ParseScene(std::string_view text, const std::string& source);
Result<Scene> LoadScene(const std::string& path);

/// The scene as an octoguard-scene/1 document that ParseScene reads back to
/// the same scene (robots written out link by link, whatever they were read
/// from; numbers with 17 significant digits, rotations as roll-pitch-yaw).
std::string WriteScene(const Scene& scene);

/// Roll-pitch-yaw (URDF convention, R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation.
Vec3 RpyFromRotation(const Mat3& R);

/// Reads a whole file of at most kMaxDocumentBytes; the error names it.
Result<std::string> ReadFile(const std::string& path);

}  // namespace octoguard
