// Scratch space per worker thread of base/parallel.hpp's loops (the TBB type stays in base/).
#pragma once
#include <tbb/enumerable_thread_specific.h>

namespace tw {

// Scratch space of one worker thread inside parallel_for / parallel_blocks: local() is the calling
// thread's own T, made on first use (so a loop body never shares or locks its buffers).
template <class T>
using PerThread = tbb::enumerable_thread_specific<T>;

}  // namespace tw
