#pragma once
// pips's renderer as a library: read a scene file (.iv with its .csg), compile it into a World
// (the Geometry of <pips/pips.h> plus materials, lights, camera), render it, write the image.
// Provided as pips renders with it; not yet a stable API (docs/api.md).
//
// Link pips::scene (find_package(pips CONFIG REQUIRED)).

#include "core/image/image.h"
#include "core/image/image_io.h"
#include "core/render/render.h"
#include "core/world.h"
#include "scene/compile.h"
#include "scene/description.h"
#include "scene/load.h"

#include "pips/pips.h"
