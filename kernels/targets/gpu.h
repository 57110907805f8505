/* targets/gpu.h (kernels only; target.h): GPUs and every device that is not a CPU. One
 * item per work-item (CLS_LANES 1, the host's default for this target); the device hides
 * memory latency by running other work-items meanwhile, so nothing is asked ahead and
 * nothing is transposed by hand. */
#ifndef CLSHADE_TARGET_GPU_H
#define CLSHADE_TARGET_GPU_H

#define CLS_PREFETCH 0
#define cls_prefetch(p) ((void)0)
#define cls_prefetch_write(p) ((void)0)
#define cls_prefetch_lines_write(p, bytes) ((void)0)
#define cls_prefetch_record(p, bytes) ((void)0)
#define cls_prefetch_record_write(p, bytes) ((void)0)
/* Never used (if (CLS_PREFETCH) drops their code); defined so that it compiles. */
#define CLS_VERTEX_AHEAD 0u
#define CLS_SETUP_AHEAD 0u
#define CLS_SHADE_TRIANGLES_AHEAD 0u
#define CLS_SHADE_AHEAD 0u
#define CLS_SHADE_IDS_AHEAD 0u
#define CLS_RASTER_AHEAD 0u

#define CLS_INTERLEAVE_CHUNKS 0
#define CLS_SHUFFLE16 0

#endif /* CLSHADE_TARGET_GPU_H */
