#pragma once
/// Contacts of a flat finger pad: a pad lying on a flat face or along a cylinder's side touches
/// it in a patch, not a point. The patch is represented by its extreme points, each a point
/// contact with the pad's friction (the choice against a soft-finger contact is argued in
/// pad_contacts.cpp).
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/planner/contact.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <vector>

namespace primgrasp {

/// Options of the patch search. Lengths in metres.
struct PadPatchRequest {
  /// How far a pad point may be from the object's surface and still bear pressure (m, >= 0): a
  /// rubber pad's compliance under grip force. 0.5 mm: a 33 mm can then presses a flat pad
  /// along a strip 11 mm wide, the pad's whole width along the can's axis.
  double compliance = 5e-4;
  /// Pad points whose object normal turns from the nearest contact's by more than this (rad)
  /// are not in its patch (an edge or another face of the object).
  double max_normal_turn = 20.0 * M_PI / 180.0;
  /// Sample spacing on the pad's faces (m): the patch's extent is resolved to it.
  double spacing = 1e-3;
  /// Patch points closer than this (m) to a chosen extreme are not another contact (the
  /// closing's merge radius).
  double merge_radius = 3e-3;
};

/// Whether `link` is a flat pad: it hangs from a prismatic joint of a closing DOF (a
/// parallel-jaw finger). Such a pad stays parallel to the closing plane, so it lies on a flat
/// face or a side parallel to it over its whole width at any opening; a revolute finger meets
/// a flat face at an angle except at one closing value, along an edge or a point, so the
/// Barrett and the Allegro keep point contacts.
bool is_pad_link(const HandModel& hand, int link);

/// The contacts of pad `link`, posed in `world`, whose nearest contact with the object is
/// `nearest` (ContactWorld::contact(), `p_link` the nearest point on the link): the extreme
/// points of the patch of the link's faces that face the object within max_normal_turn, lie in
/// the plane of `p_link` and come within `compliance` of the object's surface (extreme along
/// the patch's two principal directions in the contact's tangent plane; at most 4, none
/// within merge_radius of another), each on the object's surface with its normal there and
/// the nearest contact's link and mu. `{nearest}` when the patch is a point (all within
/// merge_radius), and for an object whose body is a mesh (the patch search needs the
/// primitives' closed-form distances; a mesh body keeps point contacts).
std::vector<Contact> pad_patch_contacts(const ContactWorld& world, int link, const Contact& nearest,
                                        const Eigen::Vector3d& p_link,
                                        const PadPatchRequest& request = {});

}  // namespace primgrasp
