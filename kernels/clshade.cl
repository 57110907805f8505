/* clshade.cl: the whole program, the stages in pipeline order. The build embeds this
 * file with its includes expanded; CLSHADE_KERNEL_DIR loads it from disk instead. */
#include "vertex.cl"
#include "setup.cl"
#include "bin.cl"
#include "raster.cl"
#include "shade.cl"

/* The variant this program is (its build options), as the name of a kernel that is never
 * launched: the host finds it in a cached binary (host/cl/program.cpp), so that a binary
 * of another variant kept under this one's name is rebuilt from source. */
#define CLS_VARIANT_NAME_OF(t, l, r, x) cls_variant_target##t##_lanes##l##_rows##r##_textures##x
#define CLS_VARIANT_NAME(t, l, r, x) CLS_VARIANT_NAME_OF(t, l, r, x)
__kernel void CLS_VARIANT_NAME(CLS_TARGET_CPU, CLS_LANES, CLS_RASTER_ROWS, CLS_TEXTURES)(void) {}
