#pragma once
/// \file primitives.h
/// \brief Analytic test meshes (fixtures are generated, never shipped).
/// \ingroup shapes

#include "symcorr/core/mesh.h"

namespace symcorr {

/// \brief Icosphere of radius `radius` centred at the origin: the icosahedron
/// subdivided `subdivisions` times, vertices projected to the sphere.
/// 20·4^s faces, closed, genus 0, outward-facing (counter-clockwise) triangles.
TriangleMesh make_icosphere(int subdivisions, double radius = 1.0);

}  // namespace symcorr
