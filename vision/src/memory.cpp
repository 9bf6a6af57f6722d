#include "seekd/vision/memory.hpp"

#include <malloc.h>

namespace seekd::vision {

void KeepFrameBuffers() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

}  // namespace seekd::vision
