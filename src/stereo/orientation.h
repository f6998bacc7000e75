#pragma once
// Rotations of the room frame (right-handed, +y up, metres): heading/pitch/roll angles and
// look-at orientations.
//
// Heading/pitch/roll, in degrees, describe how a thing is turned away from its rest pose
// (for a screen: in a plane z = const, right along +x, up along +y, its front facing +z, so
// that a viewer looking along -z sees it face on, as OpenGL's default camera does):
//   rotation = Ry(heading) * Rx(pitch) * Rz(roll)
// applied right to left to the rest pose: roll about the thing's own normal, then pitch
// about its right axis, then heading about the room's up axis +y. Every angle is
// right-handed (counter-clockwise looking down the axis towards the origin), which for a
// screen reads from the viewer's side: heading +90 turns the viewer's line of sight to the
// left (a CAVE's left wall, front facing +x), pitch +90 tilts it up (a ceiling, front facing
// -y; pitch -90 is a floor), roll +90 turns the picture counter-clockwise.
// Multiples of 90 degrees give exact 0 and +-1 entries, so that CAVE walls written with
// angles share their edges to the last bit.

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <optional>

namespace sw::stereo {

// Ry(heading) * Rx(pitch) * Rz(roll); the columns are the rotated x, y, z axes.
glm::dmat3 rotationFromHeadingPitchRoll(double headingDeg, double pitchDeg, double rollDeg);

// Right-handed rotation by angleDeg about the room's up axis +y (exact at multiples of 90).
glm::dmat3 rotationAboutUp(double angleDeg);

// The orientation (roomFromHead) of a head at fromRoom looking at toRoom, with its up axis
// as close to upRoom as possible. The head frame looks along -z with +y up and +x right.
// Empty when toRoom == fromRoom or the line of sight is parallel to upRoom.
std::optional<glm::dquat> lookAtOrientation(const glm::dvec3& fromRoom, const glm::dvec3& toRoom,
                                            const glm::dvec3& upRoom);

// sin and cos of an angle in degrees, exact at multiples of 90 degrees.
void sinCosDeg(double angleDeg, double& sine, double& cosine);

}  // namespace sw::stereo
