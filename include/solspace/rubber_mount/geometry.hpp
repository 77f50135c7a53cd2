#pragma once
// The parametric bonded rubber mount (see docs/rubber-mount.md for the
// drawing). All lengths in mm.
//
// A cross-shaped metal core (the inner connection part) sits in the round
// bore of a metal housing (the outer connection part). The housing carries
// four lugs that fill the quadrants between the core's arms. In each quadrant
// an L-shaped rubber layer is bonded between the core and the lug: thickness
// t_l1 on the faces of the horizontal arm (normal z), t_l2 on the faces of the
// vertical arm (normal x). The section is extruded over the thickness t along
// y, the axis of the mount. Coordinates: x horizontal (the rammer's x), z
// vertical, y along the mount axis, origin at the centre of the core.
//
// Loads in z compress the layers on the horizontal arms and shear those on the
// vertical arms, loads in x the reverse, and a rotation about y compresses all
// of them with a lever of about the bore radius: this is what makes the mount
// stiff in rotation (c_ry) compared with translation, as the measured mount is.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace solspace::rubber_mount {

struct MountGeometry {
  // The paper's six design variables (Table 9), with its reference values.
  double D = 41.25;    // diameter of the housing bore
  double t = 29.3;     // thickness of the mount along its axis (y)
  double h1 = 17.0;    // local height of the core's horizontal arm (its z-extent)
  double h2 = 15.0;    // local height of the core's vertical arm, measured across it (its x-extent)
  double t_l1 = 3.1;   // rubber layer on the horizontal arm's faces
  double t_l2 = 3.05;  // rubber layer on the vertical arm's faces
  // Further details, fixed at the calibrated reference unless a problem varies them.
  double g_x = 0.59;   // clearance between the horizontal arm's tips and the bore
  double g_z = 2.45;   // clearance between the vertical arm's tips and the bore
  double r_c = 12.4;   // relief radius: no rubber nearer the axis than this (the inner corners are free)

  // The reference geometry: Table 9's values, and the further details chosen
  // so that the model reproduces the measured stiffness (Table 8).
  static MountGeometry reference() { return {}; }

  // Every parameter finite and positive, and a section that can be built:
  // the lugs inside the bore, each rubber layer with a bonded length of at
  // least min_bonded_length on both the core and the lug.
  bool IsValid(std::string* why = nullptr) const;

  // Bonded lengths of the layers in the section, measured along the lug face
  // (the shorter of its two bonded faces): horizontal-arm layer, vertical-arm layer.
  double bonded_length_horizontal() const;
  double bonded_length_vertical() const;
  static constexpr double min_bonded_length = 0.5;

  // Access by the parameter names used in problem files.
  static const std::vector<std::string>& parameter_names();
  std::optional<double> get(std::string_view name) const;
  bool set(std::string_view name, double value);  // false for an unknown name
  std::string Summary() const;  // "D = 41.25, t = 29.3, ..."
};

}  // namespace solspace::rubber_mount
