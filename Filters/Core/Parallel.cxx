#include "Parallel.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <future>
#include <memory>
#include <mutex>
#include <thread>

#if defined(MDCORE_HAVE_TBB) && !defined(MDCORE_SERIAL)
#define MDCORE_THREADED 1
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#endif

namespace mdcore
{
namespace
{
std::atomic<int> requestedThreads{ 0 };

int hardware_threads()
{
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// MDCORE_NUM_THREADS as a positive count, else 0.
int environment_threads()
{
  const char* text = std::getenv("MDCORE_NUM_THREADS");
  if (!text || !*text)
  {
    return 0;
  }
  char* end = nullptr;
  const long n = std::strtol(text, &end, 10);
  return (*end == '\0' && n > 0 && n <= 4096) ? static_cast<int>(n) : 0;
}

#ifdef MDCORE_THREADED
/// The arena of the current thread count: every loop runs in it, so nested loops and loops
/// started from two threads share its workers instead of oversubscribing the cores. Replaced
/// (not modified) when the count changes; a running loop keeps its own.
std::shared_ptr<tbb::task_arena> arena_for(int threads)
{
  static std::mutex mutex;
  static std::shared_ptr<tbb::task_arena> arena;
  std::lock_guard<std::mutex> lock(mutex);
  if (!arena || arena->max_concurrency() != threads)
  {
    arena = std::make_shared<tbb::task_arena>(threads);
  }
  return arena;
}
#endif
} // namespace

void set_thread_count(int n)
{
  requestedThreads = std::max(0, n);
}

bool threading_available()
{
#ifdef MDCORE_THREADED
  return true;
#else
  return false;
#endif
}

int thread_count()
{
  if (!threading_available())
  {
    return 1;
  }
  const int fromEnvironment = environment_threads();
  if (fromEnvironment > 0)
  {
    return fromEnvironment;
  }
  const int requested = requestedThreads.load();
  return requested > 0 ? requested : hardware_threads();
}

int chunk_count(Eigen::Index n, Eigen::Index grain)
{
  const Eigen::Index byWork = n / std::max<Eigen::Index>(grain, 1);
  return static_cast<int>(std::max<Eigen::Index>(1, std::min<Eigen::Index>(thread_count(), byWork)));
}

int parallel_chunks(Eigen::Index n,
  Eigen::Index grain,
  const std::function<void(int chunk, Eigen::Index begin, Eigen::Index end)>& body)
{
  if (n <= 0)
  {
    return 0;
  }
  const int chunks = chunk_count(n, grain);
  const auto run = [&](int c) { body(c, n * c / chunks, n * (c + 1) / chunks); };
  if (chunks == 1)
  {
    run(0);
    return 1;
  }
  parallel_tasks(chunks, run);
  return chunks;
}

void parallel_for(Eigen::Index begin,
  Eigen::Index end,
  Eigen::Index grain,
  const std::function<void(Eigen::Index, Eigen::Index)>& body)
{
  parallel_chunks(end - begin, grain, [&](int, Eigen::Index b, Eigen::Index e) { body(begin + b, begin + e); });
}

void parallel_tasks(int count, const std::function<void(int)>& task)
{
#ifdef MDCORE_THREADED
  const int threads = thread_count();
  if (threads > 1 && count > 1)
  {
    // One task per index (simple_partitioner, grain 1): which worker runs it may vary, what
    // it computes does not.
    arena_for(threads)->execute(
      [&]
      {
        tbb::parallel_for(
          tbb::blocked_range<int>(0, count, 1),
          [&](const tbb::blocked_range<int>& r)
          {
            for (int i = r.begin(); i < r.end(); ++i)
            {
              task(i);
            }
          },
          tbb::simple_partitioner());
      });
    return;
  }
#endif
  for (int i = 0; i < count; ++i)
  {
    task(i);
  }
}

void parallel_invoke(const std::function<void()>& a, const std::function<void()>& b)
{
  parallel_tasks(2, [&](int i) { i == 0 ? a() : b(); });
}

void run_concurrently(const std::function<void()>& background,
  const std::function<void()>& foreground,
  const std::function<void()>& wait)
{
#ifdef MDCORE_THREADED
  const int threads = thread_count();
  if (threads > 1)
  {
    // Both threads inside the arena: outside it, the second thread would run alongside the
    // arena's worker while the first one's loops kept that worker busy (3 threads on 2 cores:
    // at 1M faces the two analyses of a preparation took 30-40 % longer each; README, Threads).
    const std::shared_ptr<tbb::task_arena> arena = arena_for(threads);
    std::future<void> done = std::async(std::launch::async, [&]() { arena->execute(background); });
    try
    {
      arena->execute(foreground);
    }
    catch (...)
    {
      done.wait();
      throw;
    }
    while (done.wait_for(std::chrono::milliseconds(50)) == std::future_status::timeout)
    {
      wait();
    }
    done.get();
    return;
  }
#endif
  (void)wait;
  background();
  foreground();
}
} // namespace mdcore
