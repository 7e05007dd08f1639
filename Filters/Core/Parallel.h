// The core's one threading layer: a thread count and fixed-partition loops on top of TBB (or
// serial without it), so that the rest of the core stays free of any threading library.
//
// Determinism: a loop is cut into chunks that depend only on the range, the grain and the
// thread count (never on scheduling), and each chunk is one task. A caller that writes each
// output element from exactly one chunk, or keeps one partial result per chunk and combines
// them in chunk order, gets the same bits on every run at a given thread count. With one
// thread every loop is a single chunk run on the calling thread, in the serial order.
#pragma once

#include <Eigen/Core>

#include <functional>

namespace mdcore
{
/// Threads for the core's parallel loops from now on, process-wide (the VTK filters pass
/// vtkSMPTools' estimated count). n <= 0: the hardware concurrency.
void set_thread_count(int n);

/// The thread count in effect: MDCORE_NUM_THREADS (a positive integer in the environment,
/// read at every call, for benchmarks) overrides set_thread_count(); 1 in a build without TBB
/// or with MDCORE_SERIAL (the fuzz build).
int thread_count();

/// Whether this build runs loops on more than one thread at all (TBB, not MDCORE_SERIAL).
bool threading_available();

/// How many chunks parallel_chunks() cuts n items into: min(thread_count(), n / grain),
/// at least 1 (grain >= 1: the fewest items worth a task of their own).
int chunk_count(Eigen::Index n, Eigen::Index grain);

/// Runs body(chunk, begin, end) for the chunk_count(n, grain) chunks of [0, n) (chunk c is
/// [n c / C, n (c + 1) / C)), concurrently; returns when all are done, the chunk count.
/// Exceptions thrown by body propagate (one of them).
int parallel_chunks(Eigen::Index n,
  Eigen::Index grain,
  const std::function<void(int chunk, Eigen::Index begin, Eigen::Index end)>& body);

/// body(begin, end) over the chunks of [begin, end) (see parallel_chunks).
void parallel_for(Eigen::Index begin,
  Eigen::Index end,
  Eigen::Index grain,
  const std::function<void(Eigen::Index, Eigen::Index)>& body);

/// Runs task(i) for i in [0, count), each its own task (any of them concurrently, at most
/// thread_count() at a time); for independent jobs of uneven size (subtrees, drag samples).
void parallel_tasks(int count, const std::function<void(int)>& task);

/// Runs a and b, concurrently when there is more than one thread.
void parallel_invoke(const std::function<void()>& a, const std::function<void()>& b);

/// Runs `background` on another thread while this thread runs `foreground`, then calls
/// `wait` on this thread (about every 50 ms) until `background` is done; with one thread,
/// background then foreground on this thread. Both count against thread_count(): their own
/// loops share the workers of parallel_tasks(), so the cores are never oversubscribed.
/// Exceptions propagate (foreground's first).
void run_concurrently(const std::function<void()>& background,
  const std::function<void()>& foreground,
  const std::function<void()>& wait);
} // namespace mdcore
