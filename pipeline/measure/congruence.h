// Congruence of flat outlines within a tolerance, rotations and mirror images included: the one
// test fabrication's panel types and the boundary-cell shape count share (docs/fabrication.md
// "Panel types").
#pragma once
#include <vector>

#include "core/cancel.h"
#include "core/mesh.h"

namespace dupin {

//! True when outline b can be moved onto a (rotation, translation, optionally a mirror image; the
//! corners matched in cyclic order from any start) with no corner farther than `tolerance` from
//! its match, the motion being the least-squares fit of each correspondence.
bool congruent(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double tolerance);

//! #outlines the class of each outline: each joins the lowest class whose representative (its
//! first member) it is congruent with, else starts the next class, so classes are numbered in
//! order of their first member. `cancel` is checked every 256 outlines, naming `stage`.
std::vector<int> group_congruent(const std::vector<std::vector<Vec2>>& outlines, double tolerance,
                                 const CancelToken* cancel = nullptr, const char* stage = "measure");

}  // namespace dupin
