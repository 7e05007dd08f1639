// Nested dissection by breadth-first level sets. Each piece is split by a level structure
// rooted at a pseudo-peripheral vertex: among the levels near the median, the one whose "thin"
// part (its vertices with a neighbour in the next level) is smallest becomes the separator,
// ordered after both halves. O(#edges log #vertices) time.
//
// Threads: the two halves of a split share no edge (the separator lies between them), so
// large halves are dissected concurrently (Parallel.h). A piece's order depends only on its
// vertices and the graph, never on which thread ran it or when, so the order is the same at
// every thread count.
#include "Ordering.h"
#include "Parallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace mdcore
{
namespace ordering
{
namespace
{
/// A piece of the order still to be dissected: order[begin, end).
struct Task
{
  int begin, end;
};

/// Halves smaller than this are dissected on the thread that split them: a task of its own
/// would cost more than it saves.
constexpr int ParallelPieceSize = 8192;

/// The scratch of one thread of the dissection (the per-vertex arrays are shared: pieces on
/// different threads have disjoint vertices).
struct Workspace
{
  int stamp = 0; ///< the last bfs's mark in seen
  std::vector<int> levelStart, thin, buffer, subStart, subAdjacent, subOrder;
};

/// One nested dissection of G; run() gives the order.
class Dissection
{
public:
  Dissection(const Graph& G, int leafSize);
  std::vector<int> run();

private:
  void dissect(Task root, Workspace& ws);
  int bfs(int s, int id, int* queue, Workspace& ws);
  bool split(const Task& t, int id, Workspace& ws, Task halves[2]);
  void split_components(int* slice, int m, int count, const int* queue, Workspace& ws);
  void pseudo_peripheral_levels(int id, int m, int* queue, Workspace& ws);
  int separator_level(int id, int m, const int* queue, Workspace& ws);
  int partition(int* slice, int m, int best, int id, const int* queue, Workspace& ws);
  void order_leaf(int* slice, int m, int id, Workspace& ws);
  bool in_next_level(int v, int id) const;

  const int n, leafSize;
  const int* start;
  const int* adjacent;
  std::vector<int> order;
  // part[v]: the piece v belongs to (ids are unique and only grow, so stale ids never match;
  // 0: ordered). A piece's vertices are adjacent only to its own and to ordered ones, so a
  // thread reads and writes the entries of its own pieces alone.
  LargeVector<int> part, level, queue, seen, local;
  std::atomic<int> stamp{ 0 }, nextTask{ 0 };
  const bool threaded;
};

Dissection::Dissection(const Graph& G, int leafSize_)
  : n(G.n)
  , leafSize(leafSize_)
  , start(G.start.data())
  , adjacent(G.adjacent.data())
  , order(static_cast<size_t>(G.n))
  , part(static_cast<size_t>(G.n), 0)
  , level(static_cast<size_t>(G.n), 0)
  , queue(static_cast<size_t>(G.n))
  , seen(static_cast<size_t>(G.n), 0)
  , local(static_cast<size_t>(G.n), 0)
  , threaded(thread_count() > 1)
{
  for (int i = 0; i < this->n; ++i)
  {
    this->order[i] = i;
  }
}

std::vector<int> Dissection::run()
{
  Workspace ws;
  this->dissect({ 0, this->n }, ws);
  return std::move(this->order);
}

/// Orders the vertices of root, splitting until the pieces are leaves; large halves go to
/// another thread with a workspace of their own.
void Dissection::dissect(Task root, Workspace& ws)
{
  std::vector<Task> stack{ root };
  while (!stack.empty())
  {
    const Task t = stack.back();
    stack.pop_back();
    const int id = ++this->nextTask, m = t.end - t.begin;
    if (m == 0)
    {
      continue;
    }
    int* slice = this->order.data() + t.begin;
    for (int k = 0; k < m; ++k)
    {
      this->part[slice[k]] = id;
    }
    // A leaf, or a piece without a usable level set: minimum degree.
    Task halves[2];
    if (m <= this->leafSize || !this->split(t, id, ws, halves))
    {
      this->order_leaf(slice, m, id, ws);
      continue;
    }
    const auto size = [](const Task& h) { return h.end - h.begin; };
    if (this->threaded && std::min(size(halves[0]), size(halves[1])) >= ParallelPieceSize)
    {
      Workspace other;
      parallel_invoke([&] { this->dissect(halves[0], ws); }, [&] { this->dissect(halves[1], other); });
      continue;
    }
    stack.push_back(halves[1]);
    stack.push_back(halves[0]);
  }
}

/// Breadth-first search from s within task id. Out: queue[0, count) in level order, level[v],
/// ws.levelStart (#levels + 1 offsets into queue), seen[v] == ws.stamp for the vertices
/// reached. Returns count.
int Dissection::bfs(int s, int id, int* queue, Workspace& ws)
{
  const int stamp = ws.stamp = ++this->stamp;
  ws.levelStart.assign(1, 0);
  int head = 0, tail = 0;
  queue[tail++] = s;
  this->seen[s] = stamp;
  this->level[s] = 0;
  while (head < tail)
  {
    const int v = queue[head];
    if (this->level[v] != static_cast<int>(ws.levelStart.size()) - 1)
    {
      ws.levelStart.push_back(head);
    }
    ++head;
    for (int p = this->start[v]; p < this->start[v + 1]; ++p)
    {
      const int w = this->adjacent[p];
      if (this->part[w] == id && this->seen[w] != stamp)
      {
        this->seen[w] = stamp;
        this->level[w] = this->level[v] + 1;
        queue[tail++] = w;
      }
    }
  }
  ws.levelStart.push_back(tail);
  return tail;
}

/// Splits task t (its m vertices marked id) into halves: its first vertex's connected
/// component and the rest if it is disconnected, else the two sides of a separator, which is
/// ordered after them. Returns false (halves unset) if no level set is a usable separator.
bool Dissection::split(const Task& t, int id, Workspace& ws, Task halves[2])
{
  int* slice = this->order.data() + t.begin;
  int* queue = this->queue.data() + t.begin; // the piece's own stretch of the shared queue
  const int m = t.end - t.begin;
  const int count = this->bfs(slice[0], id, queue, ws);
  if (count < m)
  {
    this->split_components(slice, m, count, queue, ws);
    halves[0] = { t.begin, t.begin + count };
    halves[1] = { t.begin + count, t.end };
    return true;
  }
  this->pseudo_peripheral_levels(id, m, queue, ws);
  const int best = this->separator_level(id, m, queue, ws);
  if (best < 0)
  {
    return false;
  }
  const int a = this->partition(slice, m, best, id, queue, ws), separatorSize = ws.thin[best];
  halves[0] = { t.begin, t.begin + a };
  halves[1] = { t.begin + a, t.begin + m - separatorSize };
  return true;
}

/// slice (m vertices) <- [the count reached by the last bfs, in its order][the others].
void Dissection::split_components(int* slice, int m, int count, const int* queue, Workspace& ws)
{
  ws.buffer.clear();
  for (int k = 0; k < m; ++k)
  {
    if (this->seen[slice[k]] != ws.stamp)
    {
      ws.buffer.push_back(slice[k]);
    }
  }
  std::copy(queue, queue + count, slice);
  std::copy(ws.buffer.begin(), ws.buffer.end(), slice + count);
}

/// The level structure of task id (connected, m vertices) from a pseudo-peripheral root: the
/// search restarts from a minimum-degree vertex of the last level while the eccentricity grows
/// (at most twice).
void Dissection::pseudo_peripheral_levels(int id, int m, int* queue, Workspace& ws)
{
  for (int sweep = 0, eccentricity = static_cast<int>(ws.levelStart.size()) - 2; sweep < 2; ++sweep)
  {
    const int last = ws.levelStart[ws.levelStart.size() - 2];
    int root = queue[last], degree = this->n + 1;
    for (int k = last; k < m; ++k)
    {
      const int v = queue[k];
      if (this->start[v + 1] - this->start[v] < degree)
      {
        degree = this->start[v + 1] - this->start[v];
        root = v;
      }
    }
    this->bfs(root, id, queue, ws);
    const int e = static_cast<int>(ws.levelStart.size()) - 2;
    if (e <= eccentricity)
    {
      break;
    }
    eccentricity = e;
  }
}

/// True if v has a neighbour in task id one level further from the root.
bool Dissection::in_next_level(int v, int id) const
{
  for (int p = this->start[v]; p < this->start[v + 1]; ++p)
  {
    if (this->part[this->adjacent[p]] == id && this->level[this->adjacent[p]] == this->level[v] + 1)
    {
      return true;
    }
  }
  return false;
}

/// The separator's level in the current level structure of task id (m vertices): among the
/// inner levels whose middle lies within 0.3-0.7 of the piece, the one with the fewest thin
/// vertices (thin[l]: those with a neighbour in level l + 1), the more central one on a tie.
/// -1 if there is none.
int Dissection::separator_level(int id, int m, const int* queue, Workspace& ws)
{
  const int numLevels = static_cast<int>(ws.levelStart.size()) - 1;
  ws.thin.assign(static_cast<size_t>(numLevels), 0);
  for (int l = 0; l + 1 < numLevels; ++l)
  {
    for (int k = ws.levelStart[l]; k < ws.levelStart[l + 1]; ++k)
    {
      ws.thin[l] += this->in_next_level(queue[k], id) ? 1 : 0;
    }
  }
  int best = -1;
  double bestSize = 0.0, bestImbalance = 0.0;
  for (int l = 1; l + 1 < numLevels; ++l)
  {
    const double fraction = (ws.levelStart[l] + 0.5 * (ws.levelStart[l + 1] - ws.levelStart[l])) / m;
    const double imbalance = std::abs(fraction - 0.5);
    if (imbalance <= 0.2 &&
        (best < 0 || ws.thin[l] < bestSize || (ws.thin[l] == bestSize && imbalance < bestImbalance)))
    {
      best = l;
      bestSize = ws.thin[l];
      bestImbalance = imbalance;
    }
  }
  return best;
}

/// slice (m vertices of task id) <- [A: levels < best and the rest of level best][B: levels >
/// best][separator: the thin vertices of level best], the separator marked ordered. Returns
/// the size of A.
int Dissection::partition(int* slice, int m, int best, int id, const int* queue, Workspace& ws)
{
  const int separatorSize = ws.thin[best];
  int a = 0, s = m - separatorSize;
  for (int k = 0; k < ws.levelStart[best]; ++k)
  {
    slice[a++] = queue[k];
  }
  for (int k = ws.levelStart[best]; k < ws.levelStart[best + 1]; ++k)
  {
    const int v = queue[k];
    slice[this->in_next_level(v, id) ? s++ : a++] = v;
  }
  std::copy(queue + ws.levelStart[best + 1], queue + m, slice + a);
  for (int k = m - separatorSize; k < m; ++k)
  {
    this->part[slice[k]] = 0;
  }
  return a;
}

/// slice (m vertices of task id) <- its minimum degree order on the subgraph it induces; marks
/// them ordered.
void Dissection::order_leaf(int* slice, int m, int id, Workspace& ws)
{
  ws.subStart.assign(1, 0);
  ws.subAdjacent.clear();
  for (int k = 0; k < m; ++k)
  {
    this->local[slice[k]] = k;
  }
  for (int k = 0; k < m; ++k)
  {
    const int v = slice[k];
    for (int p = this->start[v]; p < this->start[v + 1]; ++p)
    {
      if (this->part[this->adjacent[p]] == id)
      {
        ws.subAdjacent.push_back(this->local[this->adjacent[p]]);
      }
    }
    ws.subStart.push_back(static_cast<int>(ws.subAdjacent.size()));
  }
  ws.subOrder.resize(static_cast<size_t>(m));
  minimum_degree(m, ws.subStart.data(), ws.subAdjacent.data(), ws.subOrder.data());
  ws.buffer.assign(slice, slice + m);
  for (int k = 0; k < m; ++k)
  {
    slice[k] = ws.buffer[ws.subOrder[k]];
  }
  for (int k = 0; k < m; ++k)
  {
    this->part[slice[k]] = 0;
  }
}
} // namespace

std::vector<int> nested_dissection(const Graph& G, int leafSize)
{
  return Dissection(G, leafSize).run();
}
} // namespace ordering
} // namespace mdcore
