#pragma once
/// \file procedural.h
/// \brief Procedural test shapes with a known curve-skeleton topology.
/// \ingroup shapes
///
/// Every shape is the zero level set of a signed distance field (SDF) made of
/// a smooth union of primitives (tapered capsules, spheres, ellipsoids, tori,
/// rounded boxes). The SDF is sampled on a regular grid aligned with the
/// world origin (sample (i, j, k) at (i, j, k) × voxel_size, so shapes that are
/// mirror-symmetric about a coordinate plane through the origin are sampled
/// symmetrically) and contoured with OpenVDB `volumeToMesh` (isovalue 0,
/// adaptivity 0, see `contour_sampled_field`). The result is a closed,
/// outward-oriented triangle mesh; the output is deterministic.
///
/// Smooth union: with d_min the smallest primitive distance at a point and k
/// the blend radius, the field is d_min − Σ_{i ≠ argmin} k/4 · h_i² with
/// h_i = max(k − (d_i − d_min), 0) / k. For two primitives this is the usual
/// polynomial smooth minimum; for more it is independent of the primitive
/// order (so symmetric inputs give exactly symmetric fields).
///
/// Conventions of the named shapes: units are roughly metres, z is up, the
/// shapes stand on (or are centred near) the origin. At the default voxel size
/// (0.02) they have about 4.5k–31k faces (humanoid 13k, quadruped 22k, torus
/// 22k, double torus 25k, octopus 20k, limbed body k = 4 25k, stick 4.6k,
/// block 9.5k); the count scales like 1 / voxel_size². "Ends" below are the
/// expected degree-1 nodes of a curve skeleton, "junctions" the expected
/// branching regions (a skeletonizer may split one junction region into
/// several nearby degree-3 nodes), "loops" the independent cycles (= genus).
/// The limbs are far enough apart (more than the blend radius) not to fuse at
/// voxel sizes up to ~0.03; the tests check this by cutting the branches.

#include <Eigen/Core>
#include <functional>
#include <utility>
#include <vector>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// One SDF primitive. Build them with the static factory functions.
struct Primitive {
  /// Primitive kind.
  enum class Type {
    Capsule,    ///< segment a–b swept by a radius varying linearly from r0 (at a) to r1 (at b)
    Sphere,     ///< centre a, radius r0
    Ellipsoid,  ///< centre a, semi-axes `extents` along the columns of `rotation`
    Torus,      ///< centre a, symmetry axis `axis`, major radius r0, minor radius r1
    Box         ///< centre a, half sizes `extents` along the columns of `rotation`, edges rounded by r0
  };
  Type type = Type::Sphere;                                   ///< kind of primitive
  Eigen::Vector3d a = Eigen::Vector3d::Zero();                ///< capsule start / centre
  Eigen::Vector3d b = Eigen::Vector3d::Zero();                ///< capsule end (unused otherwise)
  double r0 = 0.0;                                            ///< capsule radius at a / sphere radius / torus major radius / box rounding
  double r1 = 0.0;                                            ///< capsule radius at b / torus minor radius
  Eigen::Vector3d extents = Eigen::Vector3d::Ones();          ///< ellipsoid semi-axes / box half sizes (local frame)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();            ///< torus symmetry axis (normalized on use)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();     ///< local-to-world rotation of ellipsoids and boxes

  /// Signed distance (exact for capsules, spheres, tori and boxes; a close
  /// bound for ellipsoids) from `p` to the primitive.
  double distance(const Eigen::Vector3d& p) const;
  /// Axis-aligned bounds of the primitive: {min, max}.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> bounds() const;

  /// Capsule from `a` to `b` with radius `radius_a` at `a` and `radius_b` at
  /// `b` (`radius_b` < 0: same as `radius_a`). A cone whose radius difference
  /// exceeds its length degenerates to the larger end sphere.
  static Primitive capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_a,
                           double radius_b = -1.0);
  /// Sphere.
  static Primitive sphere(const Eigen::Vector3d& center, double radius);
  /// Ellipsoid with semi-axes `radii` along the columns of `rotation`.
  static Primitive ellipsoid(const Eigen::Vector3d& center, const Eigen::Vector3d& radii,
                             const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity());
  /// Torus of major radius `major` and minor (tube) radius `minor` around `axis`.
  static Primitive torus(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double major,
                         double minor);
  /// Box of half sizes `half_sizes` whose edges and corners are rounded by
  /// `rounding` (the outer size stays `2 × half_sizes`).
  static Primitive rounded_box(const Eigen::Vector3d& center, const Eigen::Vector3d& half_sizes,
                               double rounding,
                               const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity());
};

/// How primitives are turned into a mesh.
struct ShapeOptions {
  double voxel_size = 0.02;    ///< grid spacing of the SDF samples (mesh units); faces scale like 1/voxel_size²
  double blend_radius = 0.05;  ///< smooth-union blend radius k (0 = sharp union)
  int padding_voxels = 3;      ///< empty samples added around the primitives' bounds
};

/// Smooth-union SDF value of `prims` at `p` (see the file comment).
double primitives_distance(const std::vector<Primitive>& prims, const Eigen::Vector3d& p,
                           double blend_radius);

/// \brief Mesh of the zero level set of the smooth union of `prims`.
/// Disjoint primitives give several components (all kept).
/// \throw InvalidInputError when `prims` is empty, a size is not positive or
/// not finite, or the sampling grid would exceed 2·10⁸ samples.
TriangleMesh mesh_from_primitives(const std::vector<Primitive>& prims, const ShapeOptions& opts = {});

// ---------------------------------------------------------------------------
// Named shapes (z up). Each returns a closed, edge-manifold, single-component
// mesh at sensible voxel sizes (<= ~0.03).
// ---------------------------------------------------------------------------

/// Primitives of `make_limbed_body`.
std::vector<Primitive> limbed_body_primitives(int k_limbs, double limb_length = 0.7);
/// \brief Torso capsule along x (axis segment from x = −0.8 to 0.8, radius
/// 0.2, so the torso surface ends at x = ±1.0) with `k_limbs` tapered capsule
/// limbs (radius 0.09 → 0.07, length `limb_length` from the torso surface:
/// the tip centre is 0.2 + `limb_length` from the torso axis, the tip surface
/// 0.07 further) leaving the middle of the torso radially, evenly spread in
/// the y–z plane: limb i points along (0, cos θᵢ, sin θᵢ), θᵢ = 2πi/k (limb 0
/// along +y). About 25k faces for k = 4 (12k for k = 0, 31k for k = 6, 43k
/// for k = 12) at the default voxel size.
/// Expected skeleton: k + 2 ends (two torso ends and k limb tips), one
/// junction region of degree k + 2 at the torso middle (none for k = 0), no
/// loop. Genus 0. \throw InvalidInputError unless 0 <= k_limbs <= 12.
TriangleMesh make_limbed_body(int k_limbs, double limb_length = 0.7, const ShapeOptions& opts = {});

/// Primitives of `make_quadruped`.
std::vector<Primitive> quadruped_primitives();
/// \brief Four-legged animal facing +x: ellipsoid torso (length 1.3) at
/// height 0.75, four legs to the ground (foot centres at z = 0.06,
/// x ≈ ±0.45, y = ±0.2; soles at z ≈ 0), neck rising forward to an ellipsoid
/// head (centre x = 0.98, z = 1.25), tail going back and down (tip centre
/// x = −1.2, z = 0.55). Mirror-symmetric about y = 0. Expected skeleton: 6 ends (4 feet, head, tail tip), two junction
/// regions (shoulders: 2 front legs + neck + spine; hips: 2 hind legs + tail +
/// spine), no loop. Genus 0.
TriangleMesh make_quadruped(const ShapeOptions& opts = {});

/// Primitives of `make_humanoid`.
std::vector<Primitive> humanoid_primitives();
/// \brief Standing human, 1.8 tall, facing −y, in an A-pose (arms 35° below
/// horizontal, legs apart: feet at x = ±0.2), mirror-symmetric about the
/// x = 0 plane (left/right = ±x). Expected skeleton: 5 ends (head, 2 hands,
/// 2 feet), two junction regions (shoulders: 2 arms + neck + spine; hips: 2
/// legs + spine), no loop. Genus 0.
TriangleMesh make_humanoid(const ShapeOptions& opts = {});

/// \brief `make_humanoid` with feet pointing forward (−y) from the ankles: the feet break the
/// humanoid's front/back symmetry. Without them a 180° turn about the vertical axis maps the body
/// onto itself with left and right exchanged, an orientation-preserving isometry, so no intrinsic or
/// orientation cue can tell its left from its right.
TriangleMesh make_humanoid_with_feet(const ShapeOptions& opts = {});

/// \brief Torus around the z axis (major radius `major`, tube radius `minor`,
/// centred at the origin). Expected skeleton: a single cycle (1 loop, no end,
/// no junction). Genus 1 (Euler characteristic 0).
/// \throw InvalidInputError unless 0 < minor < major.
TriangleMesh make_torus(double major = 0.5, double minor = 0.16, const ShapeOptions& opts = {});

/// Primitives of `make_double_torus`.
std::vector<Primitive> double_torus_primitives();
/// \brief Two tori (major radius 0.38, tube 0.13) around z, centred at
/// x = ±0.4, their tubes fused around x = 0 (a figure eight seen from above).
/// Expected skeleton: two cycles meeting in the middle (2 loops, no end; the
/// meeting is one degree-4 junction or two nearby degree-3 junctions).
/// Genus 2 (Euler characteristic −2).
TriangleMesh make_double_torus(const ShapeOptions& opts = {});

/// Primitives of `make_octopus`.
std::vector<Primitive> octopus_primitives(int legs = 8);
/// \brief Octopus: ellipsoid mantle (centre z = 0.55) over a spherical base,
/// and `legs` tapered two-segment legs leaving the base radially, leg i along
/// azimuth 2πi/legs from +x, going out and down to the ground then curling up
/// slightly. The shape is invariant under rotations by 2π/legs about z and
/// under the vertical mirror planes through and between the legs (dihedral
/// group D_legs; the sampling grid only has the square symmetries, so the
/// mesh is symmetric up to about one voxel): all legs are similar. Expected skeleton: legs + 1 ends (leg tips and the top of
/// the mantle), one junction region of degree legs + 1 at the base, no loop.
/// Genus 0. \throw InvalidInputError unless 2 <= legs <= 12.
TriangleMesh make_octopus(int legs = 8, const ShapeOptions& opts = {});

/// Primitives of `make_hedgehog`.
std::vector<Primitive> hedgehog_primitives(int spikes = 30);
/// \brief Hedgehog: a sphere of radius 0.3 at the origin with `spikes` thin tapered spikes
/// (length 0.35 from the surface) along the points of a Fibonacci sphere. A stress shape for the
/// search: many ends, all alike, one junction region. Expected skeleton: `spikes` ends (the
/// contraction may add one or split the junction region). \throw InvalidInputError unless
/// 4 <= spikes <= 120.
TriangleMesh make_hedgehog(int spikes = 30, const ShapeOptions& opts = {});

/// \brief Prop: straight stick (capsule) along x centred at the origin.
/// Expected skeleton: a path with 2 ends, no junction, no loop. Genus 0.
/// \throw InvalidInputError unless 0 < 2·radius < length.
TriangleMesh make_stick(double length = 1.6, double radius = 0.08, const ShapeOptions& opts = {});

/// \brief Prop: box of outer size `size` (x, y, z) centred at the origin with
/// edges rounded by `rounding`. Expected skeleton: a short path along the
/// longest axis (2 ends, no junction, no loop) or a single node for a cube.
/// Genus 0. \throw InvalidInputError unless all sizes > 2 × rounding >= 0.
TriangleMesh make_block(const Eigen::Vector3d& size = Eigen::Vector3d(0.8, 0.5, 0.4),
                        double rounding = 0.05, const ShapeOptions& opts = {});

// ---------------------------------------------------------------------------
// Mesh helpers for building test inputs.
// ---------------------------------------------------------------------------

/// \brief Concatenate meshes into one (multi-component) mesh: vertices and
/// faces in input order, indices offset; face_polygon offset so polygon ids
/// stay unique (a mesh without face_polygon counts each face as a polygon).
TriangleMesh merge_meshes(const std::vector<TriangleMesh>& meshes);

/// \brief Copy of `mesh` without the listed faces (duplicates and
/// out-of-range ids ignored). Vertices are kept unchanged (vertex ids stay
/// valid; removed faces may leave unreferenced vertices); face_polygon follows
/// the kept faces.
TriangleMesh remove_faces(const TriangleMesh& mesh, const std::vector<int>& faces);

/// Copy of `mesh` without the faces `f` for which `remove(f)` is true (see the index-list overload).
TriangleMesh remove_faces(const TriangleMesh& mesh, const std::function<bool(int)>& remove);

/// Faces whose centroid lies within `radius` of `center` (ascending ids), e.g. to punch a hole.
std::vector<int> faces_within(const TriangleMesh& mesh, const Eigen::Vector3d& center, double radius);

/// Signed volume enclosed by the faces (positive for closed outward-oriented meshes;
/// computed relative to the bounding-box centre, so exact for closed meshes anywhere).
double mesh_signed_volume(const TriangleMesh& mesh);

}  // namespace symcorr
