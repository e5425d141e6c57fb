// GLSL for ParticleRenderer's passes: the splatting compute shader (float images, and the tone
// map to the 8-bit picture), trails, and opaque marker discs on top.
#pragma once

namespace sphlab::render::shaders {

// Splats of one pyramid level (see splat_builder.hpp) into that level's float image, adding the
// bilinearly upsampled coarser level. Compiled with
//   SPRITES 1: RGBA sums, colour times weight and weight, of (1 - q^2)^2 sprites; or 0: R, column
//     density, the poly6 kernel integrated along the line of sight, amplitude (1 - q^2)^(7/2)
//     (column_kernel.hpp);
//   COARSER 1: a coarser level exists to add in;
//   FINAL 1: level 0, also tone-mapped into the 8-bit picture (sprites: mean colour with opacity
//     1 - exp(-exposure * weight) over the background, so dense regions keep their colour instead
//     of clipping to white and faint sprites still show; column density: a logarithmic colour map,
//     from a table (one fetch, where interpolating stops from a uniform array costs llvmpipe more
//     than the rest of the pass), fading into the background over the decade below its minimum,
//     so the edge of the gas is soft whatever the map's end);
//   STORE_LEVEL 1: keep the level's image (coarser levels, and level 0's column density when it
//     is read back; sprite sums in half floats, which llvmpipe stores four times faster than
//     32-bit ones).
//
// Each invocation owns one 8-pixel column of an 8 x 8 tile, so each splat record fetched is used
// for 8 pixels; the 8 invocations of a tile run as one SIMD vector on llvmpipe, and a workgroup
// stacks 8 tiles vertically. A tile gathers the splats of its own tile and of the tiles left of,
// below, and below-left of it, which is everywhere a splat at most one tile wide can come from.
// Gathering needs no atomics and gives the same sums in the same order every time.
inline constexpr const char* kSplatComputeBody = R"(
layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform usamplerBuffer u_splats;
layout(binding = 1) uniform usamplerBuffer u_tile_start;
#if SPRITES
#define Sum vec4
#define FORMAT rgba16f
#define FETCH(x, y) texelFetch(u_coarser, ivec2(x, y), 0)
#else
#define Sum float
#define FORMAT r32f
#define FETCH(x, y) texelFetch(u_coarser, ivec2(x, y), 0).r
#endif
#if STORE_LEVEL
layout(FORMAT, binding = 0) writeonly uniform image2D u_level;
#endif

uniform ivec2 u_size;   // this level's pixels
uniform ivec2 u_tiles;  // and tiles
uniform int u_first_tile;

#if COARSER
layout(binding = 2) uniform sampler2D u_coarser;

// The coarser level bilinearly interpolated at this invocation's 8 pixel centres, as GL_LINEAR
// with clamp-to-edge would give, from the 2 x 6 coarse texels around them. A fine pixel centre
// x + 0.5 is at coarse coordinate (x + 0.5) / 2: between coarse texels (x - 1) >> 1 and the next,
// three quarters of the way for even x and one quarter for odd x (the same for rows; y0 is even).
void add_coarser(inout Sum sum[8], int x, int y0) {
  ivec2 last = textureSize(u_coarser, 0) - 1;
  int left = (x - 1) >> 1;
  float right_weight = (x & 1) == 0 ? 0.75 : 0.25;
  int column0 = clamp(left, 0, last.x), column1 = clamp(left + 1, 0, last.x);
  int row0 = (y0 >> 1) - 1;
  Sum across[6];
  for (int j = 0; j < 6; ++j) {
    int row = clamp(row0 + j, 0, last.y);
    across[j] = mix(FETCH(column0, row), FETCH(column1, row), right_weight);
  }
  for (int q = 0; q < 4; ++q) {
    sum[2 * q] += mix(across[q], across[q + 1], 0.75);
    sum[2 * q + 1] += mix(across[q + 1], across[q + 2], 0.25);
  }
}
#endif

#if FINAL
layout(rgba8, binding = 1) writeonly uniform image2D u_picture;
uniform vec3 u_background;
#if SPRITES
uniform float u_exposure;

vec3 shade(vec4 sum) {
  vec3 mean_colour = sum.a > 0.0 ? sum.rgb / sum.a : vec3(0.0);
  return mix(u_background, mean_colour, 1.0 - exp(-u_exposure * sum.a));
}
#else
layout(binding = 3) uniform usamplerBuffer u_colours;  // RGBA8 along the map, 0 to 1
uniform float u_log_min;        // ln(min)
uniform float u_inv_log_range;  // 1 / ln(max / min)
uniform float u_fade;           // one decade on the map's [0, 1] scale

vec3 shade(float sigma) {
  float t = sigma > 0.0 ? (log(sigma) - u_log_min) * u_inv_log_range : -1.0e30;
  int entry = int(clamp(t, 0.0, 1.0) * float(textureSize(u_colours) - 1) + 0.5);
  vec3 colour = unpackUnorm4x8(texelFetch(u_colours, entry).x).rgb;
  return mix(u_background, colour, clamp(1.0 + t / u_fade, 0.0, 1.0));
}
#endif
#endif

void main() {
  ivec2 tile = ivec2(gl_WorkGroupID.x, gl_WorkGroupID.y * 8u + gl_LocalInvocationID.y);
  int x = tile.x * 8 + int(gl_LocalInvocationID.x);
  int y0 = tile.y * 8;
  Sum sum[8];
  for (int k = 0; k < 8; ++k) sum[k] = Sum(0.0);
#if COARSER
  add_coarser(sum, x, y0);
#endif

  if (tile.y < u_tiles.y) {
    float px = float(x) + 0.5;
    for (int row = max(tile.y - 1, 0); row <= tile.y; ++row) {
      int row_start = u_first_tile + row * u_tiles.x;
      int first = int(texelFetch(u_tile_start, row_start + max(tile.x - 1, 0)).x);
      int last = int(texelFetch(u_tile_start, row_start + tile.x + 1).x);
      for (int i = first; i < last; ++i) {
        uvec4 splat = texelFetch(u_splats, i);
        vec2 centre = uintBitsToFloat(splat.xy);
        float inv_r2 = uintBitsToFloat(splat.z);
        float dx = px - centre.x;
        float across = 1.0 - dx * dx * inv_r2;
#if SPRITES
        vec4 colour = vec4(unpackUnorm4x8(splat.w).rgb, 1.0);
#else
        float amplitude = uintBitsToFloat(splat.w);
#endif
        for (int k = 0; k < 8; ++k) {
          float dy = float(y0 + k) + 0.5 - centre.y;
          float a = max(across - dy * dy * inv_r2, 0.0);
#if SPRITES
          sum[k] += colour * (a * a);
#else
          sum[k] += amplitude * (a * a * a * sqrt(a));
#endif
        }
      }
    }
  }
  if (x >= u_size.x) return;
  for (int k = 0; k < 8; ++k) {
    ivec2 pixel = ivec2(x, y0 + k);
    if (pixel.y >= u_size.y) break;
#if STORE_LEVEL && SPRITES
    // Half floats keep stores cheap; a pixel's weight beyond their range is scaled back with its
    // colour, which keeps the mean colour (and a weight that large is fully opaque anyway).
    imageStore(u_level, pixel, sum[k] * min(1.0, 6.0e4 / max(sum[k].a, 1.0)));
#elif STORE_LEVEL
    imageStore(u_level, pixel, vec4(sum[k]));
#endif
#if FINAL
    imageStore(u_picture, pixel, vec4(shade(sum[k]), 1.0));
#endif
  }
}
)";

// Eye space looks down −z; a point at depth d projects to (x f / aspect, y f) / d. Trails need
// true clipping of segments that pass behind the camera, so depth maps to clip z = d - 2 near
// with w = d: z / w is -1 at the near plane and tends to 1 far away.
inline constexpr const char* kTrailVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_colour;  // alpha: the fade with age

uniform mat4 u_view;
uniform float u_focal;
uniform float u_aspect;
uniform float u_near;

out vec4 v_colour;

void main() {
  vec4 eye = u_view * vec4(a_position, 1.0);
  float depth = -eye.z;
  gl_Position = vec4(eye.x * u_focal / u_aspect, eye.y * u_focal, depth - 2.0 * u_near, depth);
  v_colour = a_colour;
}
)";

inline constexpr const char* kTrailFragment = R"(#version 330 core
in vec4 v_colour;
out vec4 o_colour;

void main() {
  o_colour = v_colour;
}
)";

// One screen-aligned square per marker instance (a 4-vertex strip), one pixel larger than the
// disc so its anti-aliased rim fits. Anything at or behind the camera is sent outside the clip
// volume (z = 2 w), since without a near plane w = 0 would otherwise pass clipping.
inline constexpr const char* kMarkerVertex = R"(#version 330 core
layout(location = 0) in vec3 a_centre;
layout(location = 1) in float a_radius;
layout(location = 2) in vec3 a_colour;
layout(location = 3) in float a_glow;

uniform mat4 u_view;
uniform float u_focal;
uniform float u_aspect;
uniform float u_focal_px;
uniform float u_min_radius_px;
uniform vec2 u_viewport_px;

out vec2 v_offset_px;
out float v_radius_px;
out vec3 v_colour;
out float v_glow;

void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
  vec4 eye = u_view * vec4(a_centre, 1.0);
  float depth = -eye.z;
  v_colour = a_colour;
  v_glow = a_glow;
  if (depth <= 0.0) {
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0);
    v_offset_px = vec2(0.0);
    v_radius_px = 0.0;
    return;
  }
  v_radius_px = max(a_radius * u_focal_px / depth, u_min_radius_px * (1.0 + 0.5 * a_glow));
  // A star's halo reaches four core radii.
  v_offset_px = corner * (v_radius_px * (1.0 + 3.0 * a_glow) + 1.0);
  vec2 centre_ndc = vec2(eye.x * u_focal / u_aspect, eye.y * u_focal) / depth;
  gl_Position = vec4(centre_ndc + v_offset_px * 2.0 / u_viewport_px, 0.0, 1.0);
}
)";

// Coverage of the disc by this pixel, approximated by the distance to the rim.
inline constexpr const char* kMarkerFragment = R"(#version 330 core
in vec2 v_offset_px;
in float v_radius_px;
in vec3 v_colour;
in float v_glow;
out vec4 o_colour;

void main() {
  float r = length(v_offset_px);
  float coverage = clamp(v_radius_px + 0.5 - r, 0.0, 1.0);
  if (v_glow > 0.5) {
    // A white-hot core in a halo of the colour, falling off as a Gaussian of one core radius.
    float halo = 0.8 * exp(-pow(max(r - v_radius_px, 0.0) / v_radius_px, 2.0));
    float alpha = max(coverage, halo);
    if (alpha <= 0.004) discard;
    o_colour = vec4(mix(v_colour, vec3(1.0), coverage), alpha);
    return;
  }
  if (coverage <= 0.0) discard;
  o_colour = vec4(v_colour, coverage);
}
)";

}  // namespace sphlab::render::shaders
