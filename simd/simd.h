#pragma once
// The packet vocabulary in one include.

#include "simd/arith.h"
#include "simd/mask.h"
#include "simd/memory.h"
#include "simd/vec3v.h"
#include "simd/width.h"
