// Pass 1's work for one particle, shared by the one-thread-per-particle pass (rasterize_small.comp)
// and the shared-tile pass (rasterize_tiles.comp): skips invalid particles, draws sub-pixel ones
// as one-pixel splats in fast quality, culls those that cover no pixel center (and, with
// occlusion culling, those behind the hiz marks: raster_params.glsl), draws footprints of up to
// large_threshold pixels itself, and hands bigger ones to pass 2 (rasterize_large.comp) as work
// items of kTilesPerItem tiles each, so a footprint of a million pixels is spread over hundreds of
// workgroups. If the item list is full the particle goes to the whole-particle list instead (one
// workgroup for all its pixels). classify_particle is called in uniform control flow (it counts
// per subgroup); test_sphere, which counts nothing, is the culling pass's
// (rasterize_occluded_list.comp). `slot` is the particle's place in pass 1's order.
#ifndef VKI_DRAW_PARTICLE_GLSL
#define VKI_DRAW_PARTICLE_GLSL

#extension GL_KHR_shader_subgroup_ballot : require

#include "hiz.glsl"
#include "survivor_list.glsl"

// Pixels of a footprint a thread tests, and whose keys it reads, before it updates the first
// (draw_footprint): more than 1 where the key reads miss the cache (culled frames of large key
// images), so that a thread waits on memory once a batch, not once a pixel
// (RasterOptions::pixel_batch, docs/performance.md).
layout(constant_id = 3) const uint kPixelBatch = 1u;

// Adds the counts that are not zero to `counters`.
void add_counts(RasterCounters counters, uint skipped, uint culled, uint larges, uint splats,
                uint hiddens) {
  if (skipped > 0u) atomicAdd(counters.skipped, skipped);
  if (culled > 0u) atomicAdd(counters.culled, culled);
  if (larges > 0u) atomicAdd(counters.large, larges);
  if (splats > 0u) atomicAdd(counters.splats, splats);
  if (hiddens > 0u) atomicAdd(counters.occluded, hiddens);
}

// What test_particle found of a particle, for the counters.
struct ParticleTests {
  bool skipped;   // in range, but not valid
  bool culled;    // valid, but no pixel centre can hit it
  bool large;     // a footprint for the large pass
  bool splatted;  // drawn as a one-pixel splat
  bool hidden;    // behind the hiz marks
};

// Particle `index`, `sphere` (none where !in_range): tests it, drawing it where it is a splat;
// true, with its footprint, if it is left to draw. Counts nothing.
bool test_sphere(uint index, vec4 sphere, bool in_range, out Footprint f, out ParticleTests t) {
  RasterParams p = pc.params;
  bool valid = in_range && sphere_valid(sphere);
  vec3 c;
  ivec4 box;
  bool splatted = false, drawn = false;
  bool splat_done =
      valid && p.splat_below > 0.0 && splat(camera_center(sphere), sphere.w, index, splatted);
  if (splat_done) {
    drawn = splatted;
  } else if (valid) {
    drawn = sphere_footprint(sphere, c, box);
  }
  uint area = drawn && !splat_done ? uint(box.z - box.x + 1) * uint(box.w - box.y + 1) : 0u;
  bool large = area > p.large_threshold;
  bool hidden = p.occlusion_pass == kOcclusionCulled && drawn && !splat_done && !large &&
                occluded(c, sphere.w, box);
  t = ParticleTests(in_range && !valid, valid && !drawn, large, splatted, hidden);
  f = Footprint(index, sphere.w, c, box, large);
  return drawn && !splat_done && !hidden;
}

// The particle of pass 1's `slot`: its own, or in screen-binned order the one sorted there
// (common/screen_bins.glsl), and its sphere.
uint slot_particle(uint slot, bool in_range, out vec4 sphere) {
  RasterParams p = pc.params;
  uint index = in_range && p.order != 0ul ? Order(p.order).v[slot] : slot;
  sphere = in_range ? Spheres(p.spheres).s[index] : vec4(0.0);
  return index;
}

// test_sphere for the particle of `slot`.
bool test_particle(uint slot, bool in_range, out Footprint f, out ParticleTests t) {
  vec4 sphere;
  uint index = slot_particle(slot, in_range, sphere);
  return test_sphere(index, sphere, in_range, f, t);
}

// Tests and counts the particle of `slot`; true, with its footprint, if it is left to draw.
bool classify_particle(uint slot, bool in_range, out Footprint f) {
  ParticleTests t;
  bool kept = test_particle(slot, in_range, f, t);
  // Count per subgroup, one atomic each, while control flow is still uniform.
  uint skipped = subgroupBallotBitCount(subgroupBallot(t.skipped));
  uint culled = subgroupBallotBitCount(subgroupBallot(t.culled));
  uint larges = subgroupBallotBitCount(subgroupBallot(t.large));
  uint splats = subgroupBallotBitCount(subgroupBallot(t.splatted));
  uint hiddens = subgroupBallotBitCount(subgroupBallot(t.hidden));
  if (subgroupElect()) {
    add_counts(counter_slot(gl_WorkGroupID.x * gl_NumSubgroups + gl_SubgroupID), skipped, culled,
               larges, splats, hiddens);
  }
  return kept;
}

// Hands large footprint `f` to pass 2.
void hand_to_large_pass(Footprint f) {
  RasterParams p = pc.params;
  uvec2 tiles = footprint_tiles(f.box);
  uint items = (tiles.x * tiles.y + kTilesPerItem - 1u) / kTilesPerItem;
  LargeTiles work = LargeTiles(p.large_tiles);
  uint first = atomicAdd(work.count, items);
  if (first + items <= p.large_tile_capacity && first + items >= first) {
    for (uint k = 0u; k < items; ++k) work.item[first + k] = uvec2(f.index, k * kTilesPerItem);
  } else {
    // Only the footprint whose items straddle the capacity has slots to empty: unwritten,
    // they would hold what an earlier frame left there.
    for (uint k = first; k < p.large_tile_capacity; ++k) work.item[k] = uvec2(kNoLargeItem, 0u);
    LargeList list = LargeList(p.large_list);
    list.index[atomicAdd(list.count, 1u)] = f.index;
  }
}

// Draws a footprint classify_particle left: a large one handed to pass 2, a small one here.
void draw_footprint(Footprint f) {
  if (f.large) {
    hand_to_large_pass(f);
    return;
  }
  uint index = f.index;
  ivec4 box = f.box;
  // One loop over the box's pixels, not rows then columns: lanes that run together (a
  // subgroup, or a CPU device's SIMD vector) then wait for the largest area among them, not for
  // the tallest box times the widest.
  uint area = uint(box.z - box.x + 1) * uint(box.w - box.y + 1);
  int i = box.x, j = box.y;
  for (uint q = 0u; q < area; q += kPixelBatch) {
    if (kPixelBatch == 1u) {
      raster_pixel(i, j, f.c, f.radius, index);
    } else {
      ivec2 pixel[kPixelBatch];
      float t[kPixelBatch];
      uint64_t seen[kPixelBatch];
      for (uint k = 0u; k < kPixelBatch; ++k) {
        pixel[k] = ivec2(i, j);
        t[k] = q + k < area ? ray_sphere_entry(pixel_ray(i, j), f.c, f.radius) : -1.0;
        seen[k] = kEarlyDepthTest && t[k] > 0.0 ? read_key(i, j) : ~0ul;
        if (k + 1u < kPixelBatch && ++i > box.z) {
          i = box.x;
          ++j;
        }
      }
      for (uint k = 0u; k < kPixelBatch; ++k) {
        if (t[k] > 0.0) {
          write_key_read_ahead(pixel[k].x, pixel[k].y, t[k], pixel_ray(pixel[k].x, pixel[k].y), f.c,
                               f.radius, index, seen[k]);
        }
      }
    }
    if (++i > box.z) {
      i = box.x;
      ++j;
    }
  }
}

void draw_particle(uint slot, bool in_range) {
  Footprint f;
  if (classify_particle(slot, in_range, f)) draw_footprint(f);
}

#endif
