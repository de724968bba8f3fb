// illum: header-only lighting and shading. This umbrella brings in everything that depends on
// GLM alone; include <illum/gl.hpp> (OpenGL 1.x facade), <illum/simd.hpp> (SIMD batches) and
// <illum/io/obj.hpp> (OBJ files, tinyobjloader) explicitly.
#pragma once

#include "analytic.hpp"
#include "color.hpp"
#include "error.hpp"
#include "fast_math.hpp"
#include "half.hpp"
#include "illumination.hpp"
#include "image.hpp"
#include "interpolate.hpp"
#include "light.hpp"
#include "material.hpp"
#include "math.hpp"
#include "mesh.hpp"
#include "mesh_cleanup.hpp"
#include "mesh_generators.hpp"
#include "mesh_normals.hpp"
#include "overflow.hpp"
#include "raster.hpp"
#include "reflection.hpp"
#include "renderer.hpp"
#include "scalar.hpp"
#include "subdivide.hpp"
#include "vec.hpp"
