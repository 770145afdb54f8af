#include "symcorr/shapes/procedural.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "symcorr/core/exceptions.h"
#include "symcorr/skeleton/level_set_proxy.h"

namespace symcorr {
namespace {

constexpr double kPi = 3.14159265358979323846;

double sgn(double x) { return (x > 0.0) - (x < 0.0); }

bool positive_finite(double x) { return std::isfinite(x) && x > 0.0; }

void require(bool ok, const std::string& msg) {
  if (!ok) throw InvalidInputError(msg);
}

/// iq's exact round-cone distance (segment a–b, radius ra at a, rb at b).
double round_cone_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b, double ra, double rb) {
  const Eigen::Vector3d ba = b - a;
  const double l2 = ba.squaredNorm();
  const double rr = ra - rb;
  if (l2 <= rr * rr) {  // one end sphere contains the other: the cone is the larger sphere
    return ra >= rb ? (p - a).norm() - ra : (p - b).norm() - rb;
  }
  const double a2 = l2 - rr * rr;
  const double il2 = 1.0 / l2;
  const Eigen::Vector3d pa = p - a;
  const double y = pa.dot(ba);
  const double z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2;
  const double z2 = z * z * l2;
  const double k = sgn(rr) * rr * rr * x2;
  if (sgn(z) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - rb;
  if (sgn(y) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - ra;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - ra;
}

std::string vec_str(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

void check_primitive(const Primitive& p, size_t i) {
  const std::string where = "primitive " + std::to_string(i) + ": ";
  require(p.a.allFinite() && p.b.allFinite() && p.extents.allFinite() && p.axis.allFinite() &&
              p.rotation.allFinite() && std::isfinite(p.r0) && std::isfinite(p.r1),
          where + "non-finite parameter");
  switch (p.type) {
    case Primitive::Type::Capsule:
      require(p.r0 >= 0.0 && p.r1 >= 0.0 && std::max(p.r0, p.r1) > 0.0,
              where + "capsule radii must be >= 0 with one > 0");
      break;
    case Primitive::Type::Sphere:
      require(p.r0 > 0.0, where + "sphere radius must be > 0");
      break;
    case Primitive::Type::Ellipsoid:
      require((p.extents.array() > 0.0).all(), where + "ellipsoid radii must be > 0, got " +
                                                   vec_str(p.extents));
      break;
    case Primitive::Type::Torus:
      require(p.r1 > 0.0 && p.r0 > 0.0 && p.axis.norm() > 0.0,
              where + "torus radii must be > 0 and the axis non-zero");
      break;
    case Primitive::Type::Box:
      require((p.extents.array() > 0.0).all() && p.r0 >= 0.0 &&
                  p.r0 <= p.extents.minCoeff(),
              where + "box half sizes must be > 0 and 0 <= rounding <= smallest half size");
      break;
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// Primitives
// ---------------------------------------------------------------------------

Primitive Primitive::capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_a,
                             double radius_b) {
  Primitive p;
  p.type = Type::Capsule;
  p.a = a;
  p.b = b;
  p.r0 = radius_a;
  p.r1 = radius_b < 0.0 ? radius_a : radius_b;
  return p;
}

Primitive Primitive::sphere(const Eigen::Vector3d& center, double radius) {
  Primitive p;
  p.type = Type::Sphere;
  p.a = center;
  p.r0 = radius;
  return p;
}

Primitive Primitive::ellipsoid(const Eigen::Vector3d& center, const Eigen::Vector3d& radii,
                               const Eigen::Matrix3d& rotation) {
  Primitive p;
  p.type = Type::Ellipsoid;
  p.a = center;
  p.extents = radii;
  p.rotation = rotation;
  return p;
}

Primitive Primitive::torus(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double major,
                           double minor) {
  Primitive p;
  p.type = Type::Torus;
  p.a = center;
  p.axis = axis;
  p.r0 = major;
  p.r1 = minor;
  return p;
}

Primitive Primitive::rounded_box(const Eigen::Vector3d& center, const Eigen::Vector3d& half_sizes,
                                 double rounding, const Eigen::Matrix3d& rotation) {
  Primitive p;
  p.type = Type::Box;
  p.a = center;
  p.extents = half_sizes;
  p.r0 = rounding;
  p.rotation = rotation;
  return p;
}

double Primitive::distance(const Eigen::Vector3d& p) const {
  switch (type) {
    case Type::Capsule:
      return round_cone_distance(p, a, b, r0, r1);
    case Type::Sphere:
      return (p - a).norm() - r0;
    case Type::Ellipsoid: {
      const Eigen::Vector3d q = rotation.transpose() * (p - a);
      const double k0 = q.cwiseQuotient(extents).norm();
      const double k1 = q.cwiseQuotient(extents.cwiseProduct(extents)).norm();
      if (k1 < 1e-300) return -extents.minCoeff();
      return k0 * (k0 - 1.0) / k1;
    }
    case Type::Torus: {
      const Eigen::Vector3d n = axis.normalized();
      const Eigen::Vector3d v = p - a;
      const double y = v.dot(n);
      const double radial = (v - y * n).norm();
      return std::hypot(radial - r0, y) - r1;
    }
    case Type::Box: {
      const Eigen::Vector3d q =
          (rotation.transpose() * (p - a)).cwiseAbs() - (extents - Eigen::Vector3d::Constant(r0));
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - r0;
    }
  }
  return std::numeric_limits<double>::infinity();
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> Primitive::bounds() const {
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (type) {
    case Type::Capsule: {
      const Eigen::Vector3d lo = (a.array() - r0).min(b.array() - r1);
      const Eigen::Vector3d hi = (a.array() + r0).max(b.array() + r1);
      return {lo, hi};
    }
    case Type::Sphere:
      half = Eigen::Vector3d::Constant(r0);
      break;
    case Type::Ellipsoid:
      for (int i = 0; i < 3; ++i) half[i] = rotation.row(i).transpose().cwiseProduct(extents).norm();
      break;
    case Type::Torus:
      half = Eigen::Vector3d::Constant(r0 + r1);
      break;
    case Type::Box:
      half = rotation.cwiseAbs() * extents;
      break;
  }
  return {a - half, a + half};
}

double primitives_distance(const std::vector<Primitive>& prims, const Eigen::Vector3d& p,
                           double blend_radius) {
  double m = std::numeric_limits<double>::infinity();
  size_t arg = 0;
  // Small fixed buffer for the common case; falls back to recomputation.
  double buf[64];
  const bool buffered = prims.size() <= 64;
  for (size_t i = 0; i < prims.size(); ++i) {
    const double d = prims[i].distance(p);
    if (buffered) buf[i] = d;
    if (d < m) {
      m = d;
      arg = i;
    }
  }
  const double k = blend_radius;
  if (!(k > 0.0)) return m;
  double corr = 0.0;
  for (size_t i = 0; i < prims.size(); ++i) {
    if (i == arg) continue;
    const double d = buffered ? buf[i] : prims[i].distance(p);
    const double h = (k - (d - m)) / k;
    if (h > 0.0) corr += 0.25 * k * h * h;
  }
  return m - corr;
}

TriangleMesh mesh_from_primitives(const std::vector<Primitive>& prims, const ShapeOptions& opts) {
  require(!prims.empty(), "mesh_from_primitives: no primitives");
  require(positive_finite(opts.voxel_size), "mesh_from_primitives: voxel_size must be > 0");
  require(std::isfinite(opts.blend_radius) && opts.blend_radius >= 0.0,
          "mesh_from_primitives: blend_radius must be >= 0");
  require(opts.padding_voxels >= 1, "mesh_from_primitives: padding_voxels must be >= 1");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (size_t i = 0; i < prims.size(); ++i) {
    check_primitive(prims[i], i);
    const auto b = prims[i].bounds();
    lo = lo.cwiseMin(b.first);
    hi = hi.cwiseMax(b.second);
  }
  const double h = opts.voxel_size;
  // The smooth union can bulge beyond the primitives by up to (n−1)·k/4 where
  // many meet; start with k and grow the box while the surface touches it.
  double margin = opts.blend_radius;
  for (int attempt = 0; attempt < 8; ++attempt) {
    SampledField field;
    field.voxel_size = h;
    Eigen::Vector3i first, last;
    for (int a = 0; a < 3; ++a) {
      first[a] = static_cast<int>(std::floor((lo[a] - margin) / h)) - opts.padding_voxels;
      last[a] = static_cast<int>(std::ceil((hi[a] + margin) / h)) + opts.padding_voxels;
    }
    field.first_index = first;
    field.size = last - first + Eigen::Vector3i::Ones();
    const double count = static_cast<double>(field.size.x()) * field.size.y() * field.size.z();
    require(count <= 2e8, "mesh_from_primitives: the sampling grid would have " +
                              std::to_string(count) + " samples; increase voxel_size");
    field.values.resize(static_cast<size_t>(count));
    bool touches = false;
    for (int k = 0; k < field.size.z(); ++k)
      for (int j = 0; j < field.size.y(); ++j)
        for (int i = 0; i < field.size.x(); ++i) {
          const Eigen::Vector3d p((first.x() + i) * h, (first.y() + j) * h, (first.z() + k) * h);
          const double d = primitives_distance(prims, p, opts.blend_radius);
          field.values[field.index(i, j, k)] = static_cast<float>(d);
          if (d <= 0.0 && (i == 0 || j == 0 || k == 0 || i + 1 == field.size.x() ||
                           j + 1 == field.size.y() || k + 1 == field.size.z()))
            touches = true;
        }
    if (!touches) return contour_sampled_field(field, 0.0);
    margin = 2.0 * margin + 4.0 * h;
  }
  throw InvalidInputError("mesh_from_primitives: the blended shape does not fit its bounds");
}

// ---------------------------------------------------------------------------
// Named shapes
// ---------------------------------------------------------------------------

std::vector<Primitive> limbed_body_primitives(int k_limbs, double limb_length) {
  require(k_limbs >= 0 && k_limbs <= 12, "make_limbed_body: k_limbs must be in [0, 12], got " +
                                             std::to_string(k_limbs));
  require(positive_finite(limb_length), "make_limbed_body: limb_length must be > 0");
  const double torso_r = 0.2;
  std::vector<Primitive> prims;
  prims.push_back(Primitive::capsule({-0.8, 0, 0}, {0.8, 0, 0}, torso_r));
  for (int i = 0; i < k_limbs; ++i) {
    const double t = 2.0 * kPi * i / k_limbs;
    const Eigen::Vector3d d(0.0, std::cos(t), std::sin(t));
    prims.push_back(Primitive::capsule(0.05 * d, (torso_r + limb_length) * d, 0.09, 0.07));
  }
  return prims;
}

TriangleMesh make_limbed_body(int k_limbs, double limb_length, const ShapeOptions& opts) {
  return mesh_from_primitives(limbed_body_primitives(k_limbs, limb_length), opts);
}

std::vector<Primitive> quadruped_primitives() {
  std::vector<Primitive> p;
  p.push_back(Primitive::ellipsoid({0, 0, 0.75}, {0.65, 0.22, 0.2}));  // torso
  for (double x : {0.45, -0.45})
    for (double s : {1.0, -1.0})
      p.push_back(Primitive::capsule({x, s * 0.12, 0.72}, {x + 0.02, s * 0.2, 0.06}, 0.085, 0.06));
  p.push_back(Primitive::capsule({0.5, 0, 0.85}, {0.85, 0, 1.2}, 0.1, 0.075));   // neck
  p.push_back(Primitive::ellipsoid({0.98, 0, 1.25}, {0.18, 0.1, 0.1}));           // head
  p.push_back(Primitive::capsule({-0.55, 0, 0.8}, {-1.2, 0, 0.55}, 0.06, 0.04));  // tail
  return p;
}

TriangleMesh make_quadruped(const ShapeOptions& opts) {
  return mesh_from_primitives(quadruped_primitives(), opts);
}

std::vector<Primitive> humanoid_primitives() {
  std::vector<Primitive> p;
  p.push_back(Primitive::ellipsoid({0, 0, 1.3}, {0.19, 0.12, 0.25}));         // chest
  p.push_back(Primitive::capsule({0, 0, 0.95}, {0, 0, 1.2}, 0.125));          // abdomen
  p.push_back(Primitive::ellipsoid({0, 0, 0.95}, {0.17, 0.11, 0.12}));        // hips
  p.push_back(Primitive::capsule({0, 0, 1.5}, {0, 0, 1.62}, 0.055));           // neck
  p.push_back(Primitive::ellipsoid({0, 0, 1.7}, {0.09, 0.1, 0.115}));         // head
  const double c = std::cos(35.0 * kPi / 180.0), s = std::sin(35.0 * kPi / 180.0);
  for (double side : {1.0, -1.0}) {
    const Eigen::Vector3d shoulder(side * 0.2, 0, 1.45);
    p.push_back(Primitive::capsule(shoulder, shoulder + 0.62 * Eigen::Vector3d(side * c, 0, -s),
                                   0.055, 0.04));                              // arm
    p.push_back(Primitive::capsule({side * 0.09, 0, 0.92}, {side * 0.2, 0, 0.06}, 0.075, 0.05));  // leg
  }
  return p;
}

TriangleMesh make_humanoid(const ShapeOptions& opts) {
  return mesh_from_primitives(humanoid_primitives(), opts);
}

TriangleMesh make_humanoid_with_feet(const ShapeOptions& opts) {
  std::vector<Primitive> p = humanoid_primitives();
  for (double side : {1.0, -1.0})
    p.push_back(Primitive::capsule({side * 0.2, 0, 0.07}, {side * 0.21, -0.17, 0.04}, 0.05, 0.035));  // foot
  return mesh_from_primitives(p, opts);
}

TriangleMesh make_torus(double major, double minor, const ShapeOptions& opts) {
  require(positive_finite(major) && positive_finite(minor) && minor < major,
          "make_torus: need 0 < minor < major");
  return mesh_from_primitives({Primitive::torus({0, 0, 0}, {0, 0, 1}, major, minor)}, opts);
}

std::vector<Primitive> double_torus_primitives() {
  return {Primitive::torus({-0.4, 0, 0}, {0, 0, 1}, 0.38, 0.13),
          Primitive::torus({0.4, 0, 0}, {0, 0, 1}, 0.38, 0.13)};
}

TriangleMesh make_double_torus(const ShapeOptions& opts) {
  return mesh_from_primitives(double_torus_primitives(), opts);
}

std::vector<Primitive> octopus_primitives(int legs) {
  require(legs >= 2 && legs <= 12, "make_octopus: legs must be in [2, 12], got " +
                                       std::to_string(legs));
  std::vector<Primitive> p;
  p.push_back(Primitive::ellipsoid({0, 0, 0.55}, {0.22, 0.22, 0.3}));  // mantle
  p.push_back(Primitive::sphere({0, 0, 0.22}, 0.2));                    // base
  for (int i = 0; i < legs; ++i) {
    const double t = 2.0 * kPi * i / legs;
    const Eigen::Vector3d u(std::cos(t), std::sin(t), 0.0), z(0, 0, 1);
    const Eigen::Vector3d a = 0.1 * u + 0.2 * z, b = 0.45 * u + 0.07 * z, c = 0.85 * u + 0.14 * z;
    p.push_back(Primitive::capsule(a, b, 0.07, 0.05));
    p.push_back(Primitive::capsule(b, c, 0.05, 0.035));
  }
  return p;
}

TriangleMesh make_octopus(int legs, const ShapeOptions& opts) {
  return mesh_from_primitives(octopus_primitives(legs), opts);
}

std::vector<Primitive> hedgehog_primitives(int spikes) {
  require(spikes >= 4 && spikes <= 120, "make_hedgehog: spikes must be in [4, 120], got " + std::to_string(spikes));
  std::vector<Primitive> p;
  p.push_back(Primitive::sphere({0, 0, 0}, 0.3));
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < spikes; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / spikes, r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d u(r * std::cos(golden * i), r * std::sin(golden * i), z);
    p.push_back(Primitive::capsule(0.25 * u, 0.65 * u, 0.045, 0.025));
  }
  return p;
}

TriangleMesh make_hedgehog(int spikes, const ShapeOptions& opts) {
  return mesh_from_primitives(hedgehog_primitives(spikes), opts);
}

TriangleMesh make_stick(double length, double radius, const ShapeOptions& opts) {
  require(positive_finite(length) && positive_finite(radius) && 2.0 * radius < length,
          "make_stick: need 0 < 2·radius < length");
  const double half = 0.5 * length - radius;
  return mesh_from_primitives({Primitive::capsule({-half, 0, 0}, {half, 0, 0}, radius)}, opts);
}

TriangleMesh make_block(const Eigen::Vector3d& size, double rounding, const ShapeOptions& opts) {
  require(size.allFinite() && std::isfinite(rounding) && rounding >= 0.0 &&
              (size.array() > 2.0 * rounding).all(),
          "make_block: need all sizes > 2·rounding >= 0");
  return mesh_from_primitives({Primitive::rounded_box({0, 0, 0}, 0.5 * size, rounding)}, opts);
}

// ---------------------------------------------------------------------------
// Mesh helpers
// ---------------------------------------------------------------------------

TriangleMesh merge_meshes(const std::vector<TriangleMesh>& meshes) {
  Eigen::Index nv = 0, nf = 0;
  for (const auto& m : meshes) {
    nv += m.V.rows();
    nf += m.F.rows();
  }
  TriangleMesh out;
  out.V.resize(nv, 3);
  out.F.resize(nf, 3);
  out.face_polygon.reserve(static_cast<size_t>(nf));
  Eigen::Index v0 = 0, f0 = 0;
  int p0 = 0;
  for (const auto& m : meshes) {
    if (m.V.rows() > 0) out.V.middleRows(v0, m.V.rows()) = m.V;
    if (m.F.rows() > 0) out.F.middleRows(f0, m.F.rows()) = m.F.array() + static_cast<int>(v0);
    const bool has_poly = static_cast<Eigen::Index>(m.face_polygon.size()) == m.F.rows();
    int pmax = -1;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
      const int poly = has_poly ? m.face_polygon[f] : static_cast<int>(f);
      out.face_polygon.push_back(p0 + poly);
      pmax = std::max(pmax, poly);
    }
    p0 += pmax + 1;
    v0 += m.V.rows();
    f0 += m.F.rows();
  }
  return out;
}

TriangleMesh remove_faces(const TriangleMesh& mesh, const std::function<bool(int)>& remove) {
  std::vector<int> kept;
  kept.reserve(mesh.F.rows());
  for (int f = 0; f < mesh.n_faces(); ++f)
    if (!remove || !remove(f)) kept.push_back(f);
  TriangleMesh out;
  out.V = mesh.V;
  out.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
  const bool has_poly = static_cast<int>(mesh.face_polygon.size()) == mesh.n_faces();
  out.face_polygon.resize(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    out.F.row(static_cast<Eigen::Index>(i)) = mesh.F.row(kept[i]);
    out.face_polygon[i] = has_poly ? mesh.face_polygon[kept[i]] : kept[i];
  }
  return out;
}

TriangleMesh remove_faces(const TriangleMesh& mesh, const std::vector<int>& faces) {
  std::vector<bool> drop(mesh.n_faces(), false);
  for (int f : faces)
    if (f >= 0 && f < mesh.n_faces()) drop[f] = true;
  return remove_faces(mesh, std::function<bool(int)>([&drop](int f) { return drop[f]; }));
}

std::vector<int> faces_within(const TriangleMesh& mesh, const Eigen::Vector3d& center, double radius) {
  std::vector<int> out;
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const Eigen::Vector3d c = (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) +
                               mesh.V.row(mesh.F(f, 2))).transpose() / 3.0;
    if ((c - center).norm() <= radius) out.push_back(f);
  }
  return out;
}

double mesh_signed_volume(const TriangleMesh& mesh) {
  if (mesh.n_faces() == 0 || mesh.n_vertices() == 0) return 0.0;
  // Relative to the bounding-box centre: exact for closed meshes, and free of
  // cancellation for meshes far from the origin.
  const Eigen::Vector3d o =
      0.5 * (mesh.V.colwise().minCoeff() + mesh.V.colwise().maxCoeff()).transpose();
  double v6 = 0.0;
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)).transpose() - o;
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1)).transpose() - o;
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2)).transpose() - o;
    v6 += a.dot(b.cross(c));
  }
  return v6 / 6.0;
}

}  // namespace symcorr
