// beeview session: fingerprints of what a benchmark or a flight measured
// (the eye, the skydome), and the one-line description of a set-up.
#pragma once

#include <Eigen/Core>
#include <string>

#include "beeview/render/camera.h"
#include "beeview/render/compound_eye.h"
#include "beeview/render/skydome.h"
#include "beeview/session/view_options.h"
#include "beeview/session/view_setup.h"

namespace beeview::session {

// FNV-1a 64 of `bytes` as 16 hex digits: a fingerprint (not a cryptographic hash).
std::string fnv1a64_hex(const std::string& bytes);
// Fingerprint of an eye: both eyes' offsets and every ommatidium's
// direction, acceptance angle and origin (16 hex digits).
std::string eye_checksum(const render::CompoundEye& eye);
// Fingerprint of a skydome (`up`: the scene's unit up vector): its geometry
// and its colour seen from its centre in 13 x 7 fixed directions.
std::string skydome_checksum(const render::Skydome& sky, const Eigen::Vector3d& up);

// One line saying what a benchmark measured, for its report: the pose (as
// describe_pose, plus the forward and up vectors), the eye (ommatidia,
// acceptance range, checksum), (for the commands that use them) the texture
// lookup and the declared effects, and the skydome loaded (its checksum).
std::string describe_setup(const ViewOptions& o, const LoadedScene& scene, const render::Pose& pose,
                           const render::CompoundEye& eye, bool textures = true, bool effects = true);

}  // namespace beeview::session
