#version 460
// Compute rasterizer, pass 1 with occlusion culling on GPUs, after the first hiz marks
// (raster_params.glsl) and their dilation (hiz_dilate.comp): each thread tests kCullBatches
// particles, one batch of its workgroup's 128 after another, in input or screen-binned order,
// first against one word of the dilated marks. The spheres that leaves wait in their subgroup's
// queue until its last batch; then the subgroup tests them exactly, marks the hiz with those it
// keeps and appends their small footprints to the survivor list, which rasterize_survivors.comp
// tests again and draws with every lane busy (large ones go to pass 2), each lane one sphere.
// Marking as found ran the marks with one or two lanes of 32 in most subgroups: this pass is
// bound by issuing instructions (docs/performance.md). It draws only splats: no footprint's pixel
// loop is in this pipeline, whose registers would limit the workgroups that hide its reads'
// latency. Each subgroup sums its counts over its batches, and the workgroup adds them to the
// counters once.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require

layout(local_size_x = 128) in;

#define VKI_HIZ_TEST_UNROLLED
#define VKI_PUSH_GROUP_BASE
#include "common/draw_particle.glsl"

// The places of the input pass 1 reads from at once (RasterOptions::cull_streams): a constant, so
// that the divisions below are multiplies (id 6; 5 is the occluders' kMarkedRunsEvery).
layout(constant_id = 6) const uint kCullStreams = 1u;
// The particles each thread tests (RasterOptions::cull_batches; id 7).
layout(constant_id = 7) const uint kCullBatches = 1u;

// Each subgroup's spheres that the dilated word leaves until its last batch (up to
// gl_SubgroupSize a batch), then those the exact test keeps until they are marked and listed: the
// exact test, the marks and the list's slots run outside the batches' loop, with every lane busy
// and without raising the loop's registers. Their indices; a kept one's top bit set where large
// (handed to pass 2 already, so only marked): a chunk holds at most 2^31 particles
// (kMostChunkParticles). The queues need full subgroups (gl_NumSubgroups x gl_SubgroupSize = 128
// invocations), which Vulkan promises only to a pipeline that asks: this one does
// (VK_PIPELINE_SHADER_STAGE_CREATE_REQUIRE_FULL_SUBGROUPS_BIT; survivors_listed in
// render/compute_rasterizer.hpp).
shared uint queued_index[128u * kCullBatches];
const uint kQueuedLarge = 0x80000000u;
// The workgroup's counts: skipped and culled, large and splats (16 bits each), occluded.
shared uint group_counts[3];

// Marks the hiz with the queued sphere at `at` and lists it unless it is large; `holds`: whether
// the lane holds one. In uniform control flow: the list's slots are taken once a subgroup.
void mark_and_list(uint at, bool holds) {
  RasterParams p = pc.params;
  uint item = holds ? queued_index[at] : 0u, index = item & ~kQueuedLarge;
  // Read again (a cache hit: it was read a few batches ago) rather than kept in shared memory.
  vec4 sphere = holds ? Spheres(p.spheres).s[index] : vec4(0.0);
  vec3 c = camera_center(sphere);
  if (holds && p.occlusion_pass == kOcclusionCulled) mark_occluder(c, sphere.w);
  bool listed = holds && (item & kQueuedLarge) == 0u;
  uvec4 ballot = subgroupBallot(listed);
  uint appended = subgroupBallotBitCount(ballot), first = 0u;
  if (subgroupElect() && appended > 0u) first = atomicAdd(Survivors(p.survivors).count, appended);
  uint slot = subgroupBroadcastFirst(first) + subgroupBallotExclusiveBitCount(ballot);
  if (listed) store_survivor(slot, index, c);
}

void main() {
  RasterParams p = pc.params;
  // Workgroups start in order of their ids: consecutive ids take their particles from
  // kCullStreams places spread over the input, each walked in order, so that in input sorted in
  // space (cell order) the spheres drawn at one time are spread over the scene too, and
  // each finds the marks of those before it in front (raster_params.glsl).
  // The pass may come in parts (RasterOptions::cull_parts), each a stretch of consecutive
  // workgroups from pc.group_base. A grid split over two dimensions (vk::grid_for) may hold more
  // workgroups than its part, or the streams: those past them have no particles.
  const uint run = 128u * kCullBatches;
  uint in_part = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  uint group = pc.group_base + in_part;
  uint stream_groups = ((p.count + run - 1u) / run + kCullStreams - 1u) / kCullStreams;
  uint along = group / kCullStreams;
  uint first = ((group % kCullStreams) * stream_groups + along) * run + gl_LocalInvocationID.x;
  if (gl_LocalInvocationID.x < 3u) group_counts[gl_LocalInvocationID.x] = 0u;
  barrier();

  uint queue = gl_SubgroupID * gl_SubgroupSize * kCullBatches, queued = 0u;
  uint rare = 0u, rarer = 0u, hiddens = 0u;
  // First the one-load test of the dilated marks (dilated_hidden), before the box: it hides most
  // spheres, and what it leaves waits in the queue for the exact test with every lane busy.
  // The batches' count known only at run time, and the loop not unrolled: so built, the pass took
  // 2.33 ms at 100M on an H200, where with the constant count it took 2.51 (docs/performance.md).
  uint batches = along < stream_groups && in_part < pc.group_count ? kCullBatches : 0u;
  // Each sphere loaded a batch ahead of its test, so that its read waits behind the test
  // before it rather than after: 1.6% faster in cell order (docs/performance.md).
  vec4 next_sphere;
  uint next_index = slot_particle(first, batches > 0u && first < p.count, next_sphere);
  [[dont_unroll]] for (uint batch = 0u; batch < batches; ++batch) {
    uint slot = first + batch * 128u, ahead = slot + 128u;
    bool in_range = slot < p.count;
    vec4 sphere = next_sphere;
    uint index = next_index;
    next_index = slot_particle(ahead, batch + 1u < batches && ahead < p.count, next_sphere);
    bool valid = in_range && sphere_valid(sphere);
    bool hidden = valid && dilated_hidden(camera_center(sphere), sphere.w);
    rare += subgroupBallotBitCount(subgroupBallot(in_range && !valid));
    hiddens += subgroupBallotBitCount(subgroupBallot(hidden));
    bool left = valid && !hidden;
    uvec4 ballot = subgroupBallot(left);
    if (left) queued_index[queue + queued + subgroupBallotExclusiveBitCount(ballot)] = index;
    queued += subgroupBallotBitCount(ballot);
  }
  // The exact test of what is left, a subgroup's worth at a time; what it keeps goes back into the
  // queue over the entries already read.
  uint kept = 0u;
  subgroupBarrier();
  [[dont_unroll]] for (uint done = 0u; done < queued; done += gl_SubgroupSize) {
    bool holds = done + gl_SubgroupInvocationID < queued;
    uint index = holds ? queued_index[queue + done + gl_SubgroupInvocationID] : 0u;
    subgroupBarrier();  // every lane has read its entry before the kept are written
    vec4 sphere = holds ? Spheres(p.spheres).s[index] : vec4(0.0);
    Footprint f;
    ParticleTests t;
    bool keep = test_sphere(index, sphere, holds, f, t);
    rare += subgroupAdd(uint(t.culled) << 16u);
    rarer += subgroupAdd(uint(t.large) | uint(t.splatted) << 16u);
    hiddens += subgroupBallotBitCount(subgroupBallot(t.hidden));
    if (keep && f.large) hand_to_large_pass(f);
    uvec4 ballot = subgroupBallot(keep);
    if (keep)
      queued_index[queue + kept + subgroupBallotExclusiveBitCount(ballot)] =
          f.large ? index | kQueuedLarge : index;
    kept += subgroupBallotBitCount(ballot);
  }
  // Written by other lanes: read after the barrier, a subgroup's worth at a time.
  subgroupBarrier();
  [[dont_unroll]] for (uint done = 0u; done < kept; done += gl_SubgroupSize)
      mark_and_list(queue + done + gl_SubgroupInvocationID, done + gl_SubgroupInvocationID < kept);

  if (subgroupElect()) {
    if (rare > 0u) atomicAdd(group_counts[0], rare);
    if (rarer > 0u) atomicAdd(group_counts[1], rarer);
    if (hiddens > 0u) atomicAdd(group_counts[2], hiddens);
  }
  barrier();
  if (gl_LocalInvocationID.x == 0u) {
    uint counted = group_counts[0], more = group_counts[1];
    add_counts(counter_slot(group), counted & 0xffffu, counted >> 16u, more & 0xffffu, more >> 16u,
               group_counts[2]);
  }
}
