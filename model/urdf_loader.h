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
HandDescription loadUrdfFile(const std::string& path);

/// Same, from a string; `source_name` is used in messages.
HandDescription parseUrdfString(const std::string& xml, const std::string& source_name);

}  // namespace handsim
