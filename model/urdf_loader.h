// URDF -> HandDescription, on urdfdom, with checks that name the file and element.
#pragma once
#include <string>

#include "model/hand_description.h"

namespace handsim {

/// What to do with an inertia tensor whose principal moments are not physical
/// (violate λ_i + λ_j ≥ λ_k; a negative moment always does).
enum class InertiaPolicy {
  Repair,  ///< replace it by the nearest physical tensor (model/inertia_repair.h), with a warning
  Strict   ///< refuse the file (ModelError naming the link and the moments)
};

/// "repair" | "strict" -> policy. Throws std::invalid_argument naming the accepted values.
InertiaPolicy inertiaPolicyFromName(const std::string& name);

struct UrdfOptions {
  InertiaPolicy inertia = InertiaPolicy::Repair;
};

/// Parses a URDF file. Throws ModelError naming the file and the element on:
/// unreadable file, malformed XML, a joint whose parent/child link is missing,
/// a mimic naming an unknown joint (or a cycle), non-positive or non-finite mass,
/// a non-finite inertia entry, an unphysical inertia under InertiaPolicy::Strict,
/// lower limit > upper, a joint type we do not model (floating,
/// planar), a link with two parents.
///
/// Inertia: an all-zero tensor with a mass > 0 is a point mass (accepted). Under
/// InertiaPolicy::Repair (the default) an unphysical tensor is replaced by the
/// nearest physical one, same principal axes (HandDescription::inertia_repairs
/// and a line in HandDescription::warnings naming the link, the old and the new
/// principal moments).
///
/// Links without <inertial> are massless. That is accepted for the root link,
/// for links attached by a fixed joint (welded into the parent body), and for
/// a moving link with a massive moving descendant; a massless moving link with
/// no mass beyond it (a singular mass matrix) is an error, and so is a revolute
/// joint whose only mass beyond is one link with no inertia about the joint axis
/// (a point mass on the axis, or a rod along it).
///
/// Quirks of published URDFs that are accepted: unknown elements and attributes
/// (<transmission>, <gazebo>, ...; ignored), joints listed before links, comments
/// and odd whitespace, continuous joints without <limit>, effort="0" (= not given),
/// <mimic> without multiplier/offset (1 and 0). A <collision><mesh> whose file
/// cannot be found (package://pkg/... is looked up in the directories of
/// $ROS_PACKAGE_PATH; file:// and relative paths are relative to the URDF's
/// directory) is skipped, with a line in HandDescription::warnings: kinematics and
/// dynamics do not need it. <visual> is ignored.
HandDescription loadUrdfFile(const std::string& path, const UrdfOptions& options = {});

/// Same, from a string; `source_name` is used in messages, relative mesh paths
/// are resolved against `base_dir` (empty: the working directory).
HandDescription parseUrdfString(const std::string& xml, const std::string& source_name,
                                const std::string& base_dir = "", const UrdfOptions& options = {});

}  // namespace handsim
