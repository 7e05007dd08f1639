// Nested dissection by breadth-first level sets. Each piece is split by a level structure
// rooted at a pseudo-peripheral vertex: among the levels near the median, the one whose "thin"
// part (its vertices with a neighbour in the next level) is smallest becomes the separator,
// ordered after both halves. O(#edges log #vertices) time.
#include "Ordering.h"

#include <algorithm>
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

/// One nested dissection of G with its workspace; run() gives the order.
class Dissection
{
public:
  Dissection(const Graph& G, int leafSize);
  std::vector<int> run();

private:
  int bfs(int s, int id);
  bool split(const Task& t, int id, std::vector<Task>& stack);
  void split_components(int* slice, int m, int count);
  void pseudo_peripheral_levels(int id, int m);
  int separator_level(int id, int m);
  int partition(int* slice, int m, int best, int id);
  void order_leaf(int* slice, int m, int id);
  bool in_next_level(int v, int id) const;

  const int n, leafSize;
  const int* start;
  const int* adjacent;
  std::vector<int> order;
  // part[v]: the task v belongs to (task ids only grow, so stale ids never match; 0: ordered).
  LargeVector<int> part, level, queue, seen, local;
  std::vector<int> levelStart, thin, buffer, subStart, subAdjacent, subOrder;
  int stamp = 0, nextTask = 0;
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
{
  for (int i = 0; i < this->n; ++i)
  {
    this->order[i] = i;
  }
}

std::vector<int> Dissection::run()
{
  std::vector<Task> stack{ { 0, this->n } };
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
    if (m <= this->leafSize || !this->split(t, id, stack))
    {
      this->order_leaf(slice, m, id);
    }
  }
  return std::move(this->order);
}

/// Breadth-first search from s within task id. Out: queue[0, count) in level order, level[v],
/// levelStart (#levels + 1 offsets into queue), seen[v] == stamp for the vertices reached.
/// Returns count.
int Dissection::bfs(int s, int id)
{
  ++this->stamp;
  this->levelStart.assign(1, 0);
  int head = 0, tail = 0;
  this->queue[tail++] = s;
  this->seen[s] = this->stamp;
  this->level[s] = 0;
  while (head < tail)
  {
    const int v = this->queue[head];
    if (this->level[v] != static_cast<int>(this->levelStart.size()) - 1)
    {
      this->levelStart.push_back(head);
    }
    ++head;
    for (int p = this->start[v]; p < this->start[v + 1]; ++p)
    {
      const int w = this->adjacent[p];
      if (this->part[w] == id && this->seen[w] != this->stamp)
      {
        this->seen[w] = this->stamp;
        this->level[w] = this->level[v] + 1;
        this->queue[tail++] = w;
      }
    }
  }
  this->levelStart.push_back(tail);
  return tail;
}

/// Splits task t (its m vertices marked id) into new tasks on stack: its first vertex's
/// connected component and the rest if it is disconnected, else two halves with the separator
/// after them. Returns false (and pushes nothing) if no level set is a usable separator.
bool Dissection::split(const Task& t, int id, std::vector<Task>& stack)
{
  int* slice = this->order.data() + t.begin;
  const int m = t.end - t.begin;
  const int count = this->bfs(slice[0], id);
  if (count < m)
  {
    this->split_components(slice, m, count);
    stack.push_back({ t.begin + count, t.end });
    stack.push_back({ t.begin, t.begin + count });
    return true;
  }
  this->pseudo_peripheral_levels(id, m);
  const int best = this->separator_level(id, m);
  if (best < 0)
  {
    return false;
  }
  const int a = this->partition(slice, m, best, id), separatorSize = this->thin[best];
  stack.push_back({ t.begin + a, t.begin + m - separatorSize });
  stack.push_back({ t.begin, t.begin + a });
  return true;
}

/// slice (m vertices) <- [the count reached by the last bfs, in its order][the others].
void Dissection::split_components(int* slice, int m, int count)
{
  this->buffer.clear();
  for (int k = 0; k < m; ++k)
  {
    if (this->seen[slice[k]] != this->stamp)
    {
      this->buffer.push_back(slice[k]);
    }
  }
  std::copy(this->queue.begin(), this->queue.begin() + count, slice);
  std::copy(this->buffer.begin(), this->buffer.end(), slice + count);
}

/// The level structure of task id (connected, m vertices) from a pseudo-peripheral root: the
/// search restarts from a minimum-degree vertex of the last level while the eccentricity grows
/// (at most twice).
void Dissection::pseudo_peripheral_levels(int id, int m)
{
  for (int sweep = 0, eccentricity = static_cast<int>(this->levelStart.size()) - 2; sweep < 2; ++sweep)
  {
    const int last = this->levelStart[this->levelStart.size() - 2];
    int root = this->queue[last], degree = this->n + 1;
    for (int k = last; k < m; ++k)
    {
      const int v = this->queue[k];
      if (this->start[v + 1] - this->start[v] < degree)
      {
        degree = this->start[v + 1] - this->start[v];
        root = v;
      }
    }
    this->bfs(root, id);
    const int e = static_cast<int>(this->levelStart.size()) - 2;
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
int Dissection::separator_level(int id, int m)
{
  const int numLevels = static_cast<int>(this->levelStart.size()) - 1;
  this->thin.assign(static_cast<size_t>(numLevels), 0);
  for (int l = 0; l + 1 < numLevels; ++l)
  {
    for (int k = this->levelStart[l]; k < this->levelStart[l + 1]; ++k)
    {
      this->thin[l] += this->in_next_level(this->queue[k], id) ? 1 : 0;
    }
  }
  int best = -1;
  double bestSize = 0.0, bestImbalance = 0.0;
  for (int l = 1; l + 1 < numLevels; ++l)
  {
    const double fraction = (this->levelStart[l] + 0.5 * (this->levelStart[l + 1] - this->levelStart[l])) / m;
    const double imbalance = std::abs(fraction - 0.5);
    if (imbalance <= 0.2 &&
        (best < 0 || this->thin[l] < bestSize || (this->thin[l] == bestSize && imbalance < bestImbalance)))
    {
      best = l;
      bestSize = this->thin[l];
      bestImbalance = imbalance;
    }
  }
  return best;
}

/// slice (m vertices of task id) <- [A: levels < best and the rest of level best][B: levels >
/// best][separator: the thin vertices of level best], the separator marked ordered. Returns
/// the size of A.
int Dissection::partition(int* slice, int m, int best, int id)
{
  const int separatorSize = this->thin[best];
  int a = 0, s = m - separatorSize;
  for (int k = 0; k < this->levelStart[best]; ++k)
  {
    slice[a++] = this->queue[k];
  }
  for (int k = this->levelStart[best]; k < this->levelStart[best + 1]; ++k)
  {
    const int v = this->queue[k];
    slice[this->in_next_level(v, id) ? s++ : a++] = v;
  }
  std::copy(this->queue.begin() + this->levelStart[best + 1], this->queue.begin() + m, slice + a);
  for (int k = m - separatorSize; k < m; ++k)
  {
    this->part[slice[k]] = 0;
  }
  return a;
}

/// slice (m vertices of task id) <- its minimum degree order on the subgraph it induces; marks
/// them ordered.
void Dissection::order_leaf(int* slice, int m, int id)
{
  this->subStart.assign(1, 0);
  this->subAdjacent.clear();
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
        this->subAdjacent.push_back(this->local[this->adjacent[p]]);
      }
    }
    this->subStart.push_back(static_cast<int>(this->subAdjacent.size()));
  }
  this->subOrder.resize(static_cast<size_t>(m));
  minimum_degree(m, this->subStart.data(), this->subAdjacent.data(), this->subOrder.data());
  this->buffer.assign(slice, slice + m);
  for (int k = 0; k < m; ++k)
  {
    slice[k] = this->buffer[this->subOrder[k]];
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
