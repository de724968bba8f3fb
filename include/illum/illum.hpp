// illum: header-only lighting and shading. Including this header brings in the whole library.
#pragma once

#include "color.hpp"
#include "error.hpp"
#include "illumination.hpp"
#include "image.hpp"
#include "light.hpp"
#include "material.hpp"
#include "math.hpp"
#include "mesh.hpp"
#include "mesh_cleanup.hpp"
#include "mesh_generators.hpp"
#include "mesh_normals.hpp"
#include "overflow.hpp"
#include "reflection.hpp"
#include "scalar.hpp"
#include "subdivide.hpp"
#include "vec.hpp"
