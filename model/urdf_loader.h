// URDF -> HandDescription, on urdfdom, with checks that name the file and element.
#pragma once
#include <string>

#include "model/hand_description.h"

namespace handsim {

/// Parses a URDF file. Throws ModelError naming the file and the element on:
/// unreadable file, malformed XML, a joint whose parent/child link is missing,
/// a mimic naming an unknown joint (or a cycle), non-positive mass,
/// an inertia that is not positive definite (or violates the triangle
/// inequality), lower limit > upper, a joint type we do not model (floating,
/// planar), a link with two parents.
///
/// Links without <inertial> are massless. That is accepted for the root link,
/// for links attached by a fixed joint (welded into the parent body), and for
/// a moving link with a massive moving descendant; a massless moving link with
/// no mass beyond it (a singular mass matrix) is an error.
///
/// Quirks of published URDFs that are accepted: unknown elements and attributes
/// (<transmission>, <gazebo>, ...; ignored), joints listed before links, comments
/// and odd whitespace, continuous joints without <limit>, effort="0" (= not given),
/// <mimic> without multiplier/offset (1 and 0). A <collision><mesh> whose file
/// cannot be found (package://pkg/... is looked up in the directories of
/// $ROS_PACKAGE_PATH; file:// and relative paths are relative to the URDF's
/// directory) is skipped, with a line in HandDescription::warnings: kinematics and
/// dynamics do not need it. <visual> is ignored.
HandDescription loadUrdfFile(const std::string& path);

/// Same, from a string; `source_name` is used in messages, relative mesh paths
/// are resolved against `base_dir` (empty: the working directory).
HandDescription parseUrdfString(const std::string& xml, const std::string& source_name,
                                const std::string& base_dir = "");

}  // namespace handsim
