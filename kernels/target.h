/* target.h (kernels only): what is specific to a kind of device, one header per target,
 * chosen by the host with -DCLS_TARGET_CPU=1 (targets/cpu.h: CPU devices, PoCL's among
 * them) or 0 (targets/gpu.h: GPUs and every other device). Each header defines the same
 * names, and the stages use only these:
 *   CLS_PREFETCH               1 where the stages ask for cache lines ahead; the code
 *                              that does is under if (CLS_PREFETCH), so that every target
 *                              compiles it and a GPU build drops it
 *   cls_prefetch(p), cls_prefetch_write(p)   ask for the line holding p, to read or write;
 *   cls_prefetch_lines_write(p, bytes)       for every line of a span;
 *   cls_prefetch_record(p, bytes), .._write  for a record's (up to three) lines
 *   CLS_VERTEX_AHEAD .. CLS_SHADE_IDS_AHEAD  how far ahead each stage asks
 *   CLS_INTERLEAVE_CHUNKS      1 where binning's work-items take the chunks interleaved
 *   CLS_SHUFFLE16              1 where 16-lane rows and records are transposed with
 *                              clang's vector shuffles (cls_gather_rows16,
 *                              cls_store_quads16: targets/cpu.h)
 * The lane width (CLS_LANES, lanes.h) and the work-group sizes are the host's choice for
 * the target (RenderOptions::target, host/stages/stages.hpp); the results depend on
 * neither, nor on the target. Inlining is the same on every target (common.h). */
#ifndef CLSHADE_TARGET_H
#define CLSHADE_TARGET_H

#ifndef CLS_TARGET_CPU
#define CLS_TARGET_CPU 0
#endif

#if CLS_TARGET_CPU
#include "targets/cpu.h"
#else
#include "targets/gpu.h"
#endif

#endif /* CLSHADE_TARGET_H */
