/* clshade.cl: the whole program, the stages in pipeline order. The build embeds this
 * file with its includes expanded; CLSHADE_KERNEL_DIR loads it from disk instead. */
#include "vertex.cl"
#include "setup.cl"
#include "bin.cl"
#include "raster.cl"
#include "shade.cl"
