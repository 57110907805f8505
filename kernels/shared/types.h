/* types.h: every struct and bit layout that crosses the host/device boundary, written
 * once for both sides. Buffer structs hold only 32-bit scalars and float4 (OpenCL's
 * float3 is 16 bytes, glm::vec3 is 12), and the host static_asserts every size and
 * offset below.
 * Spaces: "object" is the mesh's own space, "eye" is OpenGL eye space (camera at the
 * origin looking down -z), "clip" is after the projection, "screen" is pixels with
 * y running down from the top row, "fixed" is screen * CLS_SUBPIXEL. */
#ifndef CLSHADE_TYPES_H
#define CLSHADE_TYPES_H

#include "compat.h"
#include "limits.h"

/* Shading modes (ClsObject.shading), cull modes (ClsView.cull). */
#define CLS_SHADE_FLAT 0u
#define CLS_SHADE_GOURAUD 1u
#define CLS_SHADE_PHONG 2u
#define CLS_CULL_NONE 0u
#define CLS_CULL_BACK 1u
#define CLS_CULL_FRONT 2u
/* A shading tag's mode (never an object's): phong with colour_material, whose record
 * also has the vertex colour's planes. */
#define CLS_TAG_PHONG_COLOURED 3u

/* The shading tag of a drawn triangle (ClsTriShade.tag): its material index
 * shifted past CLS_TAG_MATERIAL_SHIFT bits: the shading mode (CLS_TAG_MODE_MASK) and
 * CLS_TAG_TEXTURED, set when the material has a texture (the record then has the
 * texture coordinates' planes, and flat and gouraud records the lighting's two parts). */
#define CLS_TAG_MODE_MASK 3u
#define CLS_TAG_TEXTURED 4u
#define CLS_TAG_MATERIAL_SHIFT 3

/* Bits of shade_extras' `wanted`: which optional per-pixel outputs to write. */
#define CLS_EXTRA_OBJECT 1u
#define CLS_EXTRA_DISTANCE 2u
#define CLS_EXTRA_NORMAL_EYE 4u
#define CLS_EXTRA_NORMAL_WORLD 8u
#define CLS_EXTRA_BARYCENTRIC 16u
#define CLS_EXTRA_COVERAGE 32u /* one sample per pixel only (raster_samples writes it otherwise) */
#define CLS_EXTRA_POSITION_EYE 64u

/* setup_triangles' outcome byte per triangle, added up by setup_stats: bits 0-2 the
 * category (CLS_SETUP_*), bits 3-5 the number of pieces (at most CLS_MAX_SUBTRIS),
 * bit 6 set for a drawn triangle that was clipped. */
#define CLS_OUTCOME_CATEGORY_MASK 7u
#define CLS_OUTCOME_COUNT_SHIFT 3
#define CLS_OUTCOME_COUNT_MASK 7u
#define CLS_OUTCOME_SPLIT_SHIFT 6
/* Texture wrap modes (ClsTexture.wrap_s, wrap_t), OpenGL 2.1 section 3.8.7. */
#define CLS_WRAP_REPEAT 0u
#define CLS_WRAP_CLAMP_TO_EDGE 1u
#define CLS_WRAP_MIRRORED_REPEAT 2u
/* How a texture's texels are stored (ClsTexture.format): float RGBA, four words a
 * texel (x, y, z, w); 8-bit RGBA, one word a texel (R in its low byte, then G, B, A),
 * a channel b reading as b * (1.0f / 255.0f). */
#define CLS_TEXELS_FLOAT 0u
#define CLS_TEXELS_RGBA8 1u
/* The most mip levels of a texture (a side of at most 2^(16-1) texels). */
#define CLS_MAX_TEXTURE_LEVELS 16

/* One mesh vertex in object space, as uploaded. */
typedef struct ClsVertexIn {
    float px, py, pz; /* position, object space */
    uint32_t object;  /* index into the object table (the part of a scene object it is in) */
    float nx, ny, nz; /* normal, object space, unit length */
    float pad;
} ClsVertexIn;

/* A vertex's further attributes, a second stream beside ClsVertexIn (same index), read
 * only for the objects that use them, so that other scenes do not pay for them. */
typedef struct ClsVertexAttr {
    cls_float4 colour; /* RGBA: the ambient and diffuse colour where the object entry has
                          colour_material (else unused, white) */
    float u, v;        /* texture coordinates (UV set 0; 0 where the mesh has none);
                          v = 0 is the image's bottom row */
    float pad[2];
} ClsVertexAttr;

/* One triangle: three vertex indices (counter-clockwise = front) and its entry in the
 * object table. The triangle's index in the buffer is its scene order (object order,
 * then mesh order). */
typedef struct ClsTriangleIn {
    uint32_t v0, v1, v2;
    uint32_t object;
} ClsTriangleIn;

/* One entry per part of a scene object that has a material of its own (a mesh file's
 * sub-meshes with "material": "file"; else one per object): transforms, column-major
 * (column i = matrix[i]), material, shading, and the scene object it belongs to. */
typedef struct ClsObject {
    cls_float4 clip_from_object[4];   /* projection * view * model */
    cls_float4 eye_from_object[4];    /* view * model */
    cls_float4 normal_from_object[4]; /* inverse transpose of eye_from_object's 3x3 (w unused) */
    uint32_t material;                /* index into the material table */
    uint32_t shading;                 /* CLS_SHADE_*: the object's own, else the scene's */
    uint32_t scene_object;            /* the index of the scene's object: the object-id output */
    uint32_t colour_material;         /* 0/1: vertex colours replace the material's ambient and
                                         diffuse (glColorMaterial(GL_AMBIENT_AND_DIFFUSE)) */
} ClsObject;

/* A material (front and back use the same one): OpenGL's (CLS_MODEL_BLINN_PHONG), or
 * glTF's metallic-roughness (CLS_MODEL_PBR), whose base colour factor is `diffuse` and
 * emissive colour `emission`, the rest unused. Textures: indices into the texture
 * table, -1 for none; a PBR material's base colour and emissive entries are sRGB ones. */
typedef struct ClsMaterial {
    cls_float4 emission, ambient, diffuse, specular; /* RGBA; diffuse.w is the output alpha */
    float shininess;                                 /* [0,128] */
    int32_t texture;                                 /* Blinn-Phong: diffuse; PBR: base colour */
    float alpha_cutoff;                              /* alpha test: a fragment whose alpha is below
                                                        it is discarded; negative: no test */
    uint32_t model;                                  /* CLS_MODEL_* */
    float metallic, roughness, occlusion_strength;   /* PBR: [0, 1] */
    float pad;
    int32_t metallic_roughness_texture, emissive_texture, occlusion_texture; /* PBR only */
    int32_t pad2;
    /* PBR: each texture's coordinates (base colour, metallic-roughness, emissive,
     * occlusion: CLS_SLOT_*), s' = row0.xyz . (s, t, 1), t' = row1.xyz . (s, t, 1) (glTF's
     * KHR_texture_transform in this (s, t) space; the identity where there is none). */
    cls_float4 uv_transform[4][2];
} ClsMaterial;
#define CLS_SLOT_BASE_COLOUR 0
#define CLS_SLOT_METALLIC_ROUGHNESS 1
#define CLS_SLOT_EMISSIVE 2
#define CLS_SLOT_OCCLUSION 3
#define CLS_MODEL_BLINN_PHONG 0u
#define CLS_MODEL_PBR 1u

/* A texture's mip chain in the scene's texel array (32-bit words, each texture's texels
 * as its `format` says; row-major, row 0 the image's bottom row, t = 0): level l is
 * max(1, width >> l) by max(1, height >> l) texels from word offset[l]; levels run down
 * to 1 x 1. */
typedef struct ClsTexture {
    uint32_t width, height;  /* level 0 */
    uint32_t levels;         /* 1 + floor(log2(max(width, height))) */
    uint32_t wrap_s, wrap_t; /* CLS_WRAP_* */
    uint32_t format;         /* CLS_TEXELS_* */
    uint32_t srgb;           /* 0/1: the texels' RGB are sRGB-encoded, decoded per texel before
                                filtering (alpha is linear) */
    uint32_t pad;
    uint32_t offset[CLS_MAX_TEXTURE_LEVELS]; /* first word of each level (unused ones 0) */
} ClsTexture;

/* An OpenGL light, already in eye space. */
typedef struct ClsLight {
    cls_float4 position; /* eye space, homogeneous: w == 0 is directional */
    cls_float4 ambient, diffuse, specular;
    cls_float4 spot_direction; /* eye space, unit length (w unused) */
    float k0, k1, k2;          /* constant, linear, quadratic attenuation, >= 0 */
    float spot_cos_cutoff;     /* cos(spot_cutoff), rounded from double */
    float spot_exponent;       /* [0,128] */
    uint32_t is_spot;          /* spot_cutoff != 180 */
    uint32_t pad[2];
} ClsLight;

/* The one parameter struct, passed by value to every stage. */
typedef struct ClsView {
    uint32_t width, height;    /* pixels, 1..CLS_MAX_IMAGE_SIZE */
    uint32_t tiles_x, tiles_y; /* ceil(size / CLS_TILE_SIZE) */
    uint32_t num_vertices, num_triangles, num_lights;
    uint32_t alpha_test;       /* 0/1: some material has an alpha test (ClsMaterial.alpha_cutoff >= 0) */
    uint32_t cull;             /* CLS_CULL_* */
    uint32_t two_side;         /* 0/1: back faces lit with the negated normal */
    uint32_t local_viewer;     /* 0/1: V = normalize(-p) instead of (0,0,1) */
    uint32_t samples;          /* per pixel: 1, 2, 4, 8 or 16 (coverage.h's patterns) */
    float half_w, half_h;      /* width / 2, height / 2 */
    float guard_x, guard_y;    /* guard-band half-extent in NDC units (>= 1) */
    cls_float4 global_ambient; /* light_model.ambient */
    cls_float4 background;     /* colour of uncovered pixels */
    uint32_t shade_stride;     /* float4 per shading record (CLS_RECORD_*, ClsTriShade) */
    uint32_t shade_position;   /* 0/1: lighting needs the eye position (a local viewer, a light
                                  with position.w != 0 or a PBR material); 0: phong records hold
                                  the normal only */
    uint32_t srgb_out;         /* 0/1: the 8-bit colour is sRGB-encoded (float colour: linear) */
    uint32_t pad;
} ClsView;

/* A vertex after the vertex stage, in eye space. The vertex stage writes its clip-space
 * position to an array of its own (float4 per vertex: setup reads nothing else), and a
 * gouraud vertex's lit colours to another (`vertex_colours`: float4 per vertex and side, the
 * front's for every vertex, then with two_side the back's, lit with the negated normal,
 * clamped; textured: the primary part, the secondary in `secondary`). */
typedef struct ClsVertexOut {
    cls_float4 eye_pos;    /* eye-space position (w = 1) */
    cls_float4 eye_normal; /* eye-space unit normal (w = 0) */
} ClsVertexOut;

/* Per drawn triangle, written by shade_triangles, read by shade_pixels: attribute planes, so that a
 * pixel needs this one record (and its material) and no vertex. At screen point
 * q = (sx - a[0].w, sy - a[1].w, 1) (relative to an origin on the triangle, for
 * precision), with w = dot(w_plane, q) (proportional to 1/clip w), a plane's value
 * is value_k = dot(a[k].xyz, q) / w:
 *   flat:    colour = a[0]; textured: primary = a[2], secondary = a[3].xyz
 *   gouraud: rgba = value_0..3 (textured: the primary part; the secondary's rgb =
 *            value_4..6)
 *   phong:   eye position = value_0..2, normal ~ value_3..5 (renormalised), and with
 *            CLS_TAG_PHONG_COLOURED the vertex colour's rgba = value_6..9; untextured
 *            and uncoloured where the view's lighting needs no position
 *            (ClsView.shade_position 0): normal ~ value_0..2 only
 *   textured (any mode): texture coordinates (s, t) = value_10, value_11
 * which is perspective-correct interpolation of the vertex values (the colours and
 * normals already those of the side that faces the viewer). A record is the first
 * ClsView.shade_stride float4 of this layout, the most that any object of the view
 * needs (CLS_RECORD_*), and the records lie that many float4 apart. */
typedef struct ClsTriShade {
    float w_plane[3]; /* the plane of w */
    uint32_t tag;     /* the shading tag (material, mode: above) */
    cls_float4 a[12];
} ClsTriShade;
#define CLS_RECORD_FLAT 2u            /* w_plane and tag, a[0] */
#define CLS_RECORD_GOURAUD 5u         /* w_plane and tag, a[0..3] */
#define CLS_RECORD_PHONG_NORMAL 4u    /* w_plane and tag, a[0..2] */
#define CLS_RECORD_PHONG 7u           /* w_plane and tag, a[0..5] */
#define CLS_RECORD_PHONG_COLOURED 11u /* w_plane and tag, a[0..9] */
#define CLS_RECORD_TEXTURED 13u       /* all of it (any mode) */

/* A screen-space triangle ready to rasterize: one piece of a clipped triangle. Its edges'
 * fill rule (cls_fill_bias) and its least depth (cls_piece_zmin) follow from it. */
typedef struct ClsSetupTri {
    int32_t x[3], y[3];                  /* fixed-point screen position, counter-clockwise on screen */
    float z0, dzdx, dzdy;                /* window depth at vertex 0 and its slope per fixed unit */
    uint32_t tri;                        /* original triangle index: scene order, the depth tie-break */
    uint16_t min_x, min_y, max_x, max_y; /* pixels whose centre may be covered, inside the viewport
                                            (below CLS_MAX_IMAGE_SIZE) */
} ClsSetupTri;

/* Counters written by the kernels with 32-bit atomics (all start at 0). */
typedef struct ClsStats {
    uint32_t triangles_in;
    uint32_t culled_nonfinite;  /* a vertex had NaN/Inf */
    uint32_t culled_degenerate; /* zero area after snapping, or covers no pixel centre */
    uint32_t culled_facing;     /* removed by the cull mode */
    uint32_t clipped_out;       /* wholly outside the view volume */
    uint32_t clipped_split;     /* crossed the near or far plane (or the guard band) */
    uint32_t drawn;             /* produced at least one setup triangle */
    uint32_t setup_tris;        /* pieces produced */
    uint32_t extra_pieces;      /* pieces beyond the first of clipped triangles */
    uint32_t pad[3];
} ClsStats;

CLS_STATIC_ASSERT(sizeof(ClsTriShade) == CLS_RECORD_TEXTURED * 16, "a textured record is all of ClsTriShade");
CLS_STATIC_ASSERT(CLS_MAX_IMAGE_SIZE <= 65536, "a piece's pixel box fits 16 bits");
CLS_STATIC_ASSERT(CLS_TAG_PHONG_COLOURED <= CLS_TAG_MODE_MASK, "shading modes fit the tag");
CLS_STATIC_ASSERT(CLS_TAG_TEXTURED == CLS_TAG_MODE_MASK + 1u && CLS_TAG_TEXTURED < (1u << CLS_TAG_MATERIAL_SHIFT),
                  "the textured bit fits the tag");
CLS_STATIC_ASSERT(CLS_MAX_SUBTRIS <= CLS_OUTCOME_COUNT_MASK, "piece counts fit the outcome byte");

/* The layouts the host and the kernels agree on, checked by the host's compiler (OpenCL
 * C 1.2 has no static assertions): every struct's size, and the offsets of the fields
 * that follow padding or a change of type. */
/* clang-format off */
#define CLS_LAYOUT_SIZES(X)                                                                             \
    X(ClsVertexIn, 32) X(ClsVertexAttr, 32) X(ClsTriangleIn, 16) X(ClsObject, 208) X(ClsMaterial, 240) \
    X(ClsTexture, 96) X(ClsLight, 112) X(ClsView, 112) X(ClsVertexOut, 32) X(ClsTriShade, 208)       \
    X(ClsSetupTri, 48) X(ClsStats, 48)
#define CLS_LAYOUT_OFFSETS(X)                                                                       \
    X(ClsVertexAttr, u, 16) X(ClsObject, material, 192) X(ClsObject, scene_object, 200)           \
    X(ClsMaterial, texture, 68) X(ClsMaterial, alpha_cutoff, 72) X(ClsMaterial, metallic, 80)           \
    X(ClsMaterial, metallic_roughness_texture, 96) X(ClsMaterial, uv_transform, 112) X(ClsTexture, offset, 32)        \
    X(ClsLight, k0, 80) X(ClsView, half_w, 48) X(ClsView, global_ambient, 64)                     \
    X(ClsTriShade, tag, 12) X(ClsTriShade, a, 16) X(ClsSetupTri, z0, 24) X(ClsSetupTri, min_x, 40)
/* clang-format on */
#ifndef __OPENCL_VERSION__
#define CLS_CHECK_SIZE(T, bytes) static_assert(sizeof(T) == (bytes), #T " layout");
#define CLS_CHECK_OFFSET(T, field, at) static_assert(offsetof(T, field) == (at), #T " layout");
CLS_LAYOUT_SIZES(CLS_CHECK_SIZE)
CLS_LAYOUT_OFFSETS(CLS_CHECK_OFFSET)
#undef CLS_CHECK_SIZE
#undef CLS_CHECK_OFFSET
#endif

#endif /* CLSHADE_TYPES_H */
