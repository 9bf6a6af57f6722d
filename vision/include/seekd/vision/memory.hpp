#pragma once
// SIFT allocates tens of megabytes per frame (its doubled base image and pyramids). glibc serves
// such blocks with fresh mmaps and returns them at once, so every frame pays for the page
// faults anew: measured on the 2-core machine, 250 ms a frame instead of 40 ms. Raising the
// mmap and trim thresholds keeps the blocks in the heap for the next frame. Call once at
// start-up in a process that recognises objects (seekd, seekd-lab, the benchmarks).

namespace seekd::vision {

void KeepFrameBuffers();

}  // namespace seekd::vision
