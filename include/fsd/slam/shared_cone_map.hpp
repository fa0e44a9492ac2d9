// SPDX-License-Identifier: MIT
#pragma once
// A copy-on-write cone map shared between particles (after Montemerlo's
// FastSLAM landmark tree, keyed spatially).
//
// The world is hashed onto a 64 x 64 toroidal grid of square cells
// (cell_size_m, 4 m by default, i.e. a 256 m period: larger tracks only alias
// far cells, which the position checks filter out). A cell holds up to
// kCellCapacity cones. The 4096 cells are the leaves of a persistent 16-ary
// tree of depth 3 (root -> 16 -> 256 -> 4096). A particle's map is a handle to
// a root; copying a map (resampling) is one reference-count increment, and
// writing a cell copies only the root-to-leaf path that is still shared
// (path copying): O(log M) per touched cell, never O(M). Empty subtrees are
// null, so an empty map costs nothing.
//
// Nodes and leaves come from pools owned by this object (free lists, no
// per-node heap allocation). After reserve() the filter's steady state
// allocates nothing; if the pools run out they grow like a std::vector (the
// only allocation, amortised, reported by pool_capacity()).
//
// Reference counts are plain integers: one SharedConeMap (and the particles
// using it) belongs to one thread. They live in their own dense arrays, not in
// the nodes: cloning a node bumps the counts of its 16 children, and with the
// counts inside the (large) leaves every bump was a cache miss of its own.
// Writes need not copy at all when a path is already exclusively owned
// (count 1: mutated in place), and a leaf copy moves only its used slots.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fsd/core/assert.hpp"
#include "fsd/slam/landmark.hpp"

namespace fsd::slam {

class SharedConeMap {
 public:
  using Handle = std::uint32_t;
  static constexpr Handle kNull = 0xFFFFFFFFu;
  static constexpr int kGridBits = 6;
  static constexpr int kGrid = 1 << kGridBits;  // cells per axis
  static constexpr std::uint32_t kCells = kGrid * kGrid;
  static constexpr int kBranchBits = 4;
  static constexpr int kBranch = 1 << kBranchBits;
  static constexpr int kDepth = 3;  // inner levels: 16^3 = 4096 leaves
  static constexpr int kCellCapacity = 8;

  explicit SharedConeMap(double cell_size_m = 4.0) noexcept : cell_(cell_size_m > 0.0 ? cell_size_m : 4.0) {}
  SharedConeMap(const SharedConeMap&) = delete;
  SharedConeMap& operator=(const SharedConeMap&) = delete;
  SharedConeMap(SharedConeMap&&) noexcept = default;
  SharedConeMap& operator=(SharedConeMap&&) noexcept = default;

  /// Pre-allocates pool space so that the steady state allocates nothing.
  void reserve(std::size_t inner_nodes, std::size_t leaves) {
    inner_.reserve(inner_nodes);
    inner_refs_.reserve(inner_nodes);
    free_inner_.reserve(inner_nodes);
    leaves_.reserve(leaves);
    leaf_refs_.reserve(leaves);
    free_leaves_.reserve(leaves);
  }
  double cell_size_m() const noexcept { return cell_; }

  Handle empty() const noexcept { return kNull; }
  /// Another owner of the same map (O(1)).
  Handle share(Handle h) noexcept {
    if (h != kNull) ++inner_refs_[h];
    return h;
  }
  /// Drops one owner; frees the nodes nobody else uses.
  void release(Handle h) noexcept { release_inner(h, 0); }

  std::size_t size(Handle h) const noexcept { return h == kNull ? 0 : inner_[h].size; }

  /// Cell key of a world position.
  std::uint32_t cell_of(const Eigen::Vector2d& p) const noexcept { return key(cell_index(p.x()), cell_index(p.y())); }

  /// Calls f(LandmarkId, const Landmark&) for every cone with lo <= mean <= hi.
  template <typename F>
  void for_each_in_box(Handle h, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, F&& f) const {
    if (h == kNull) return;
    long x0 = cell_index(lo.x()), x1 = cell_index(hi.x());
    long y0 = cell_index(lo.y()), y1 = cell_index(hi.y());
    if (x1 - x0 >= kGrid) x1 = x0 + kGrid - 1;
    if (y1 - y0 >= kGrid) y1 = y0 + kGrid - 1;
    auto scan = [&](std::uint32_t k, std::uint32_t li) {
      const Leaf& leaf = leaves_[li];
      for (std::uint32_t s = 0; s < leaf.count; ++s) {
        const Eigen::Vector2d& m = leaf.items[s].mean;
        if (m.x() >= lo.x() && m.x() <= hi.x() && m.y() >= lo.y() && m.y() <= hi.y()) f(LandmarkId{k, s}, leaf.items[s]);
      }
    };
    if ((x1 - x0 + 1) * (y1 - y0 + 1) <= kSmallBox) {
      // Association-sized boxes: look all leaves up and prefetch them first,
      // so their cache misses (the dominant cost at large N) overlap.
      std::array<std::uint32_t, kSmallBox> keys, found;
      int n = 0;
      for (long cy = y0; cy <= y1; ++cy) {
        LeafCursor cur;
        for (long cx = x0; cx <= x1; ++cx) {
          const std::uint32_t k = key(cx, cy);
          const std::uint32_t li = cur.find(*this, h, k);
          if (li == kNull) continue;
          prefetch_leaf(li);
          keys[n] = k;
          found[n++] = li;
        }
      }
      for (int i = 0; i < n; ++i) scan(keys[i], found[i]);
      return;
    }
    for (long cy = y0; cy <= y1; ++cy) {
      LeafCursor cur;
      for (long cx = x0; cx <= x1; ++cx) {
        const std::uint32_t k = key(cx, cy);
        const std::uint32_t li = cur.find(*this, h, k);
        if (li != kNull) scan(k, li);
      }
    }
  }

  /// Calls f(LandmarkId, const Landmark&) for every cone of the map.
  template <typename F>
  void for_each(Handle h, F&& f) const {
    visit_all(h, 0, 0, f);
  }

  const Landmark* find(Handle h, LandmarkId id) const noexcept {
    const std::uint32_t li = h == kNull ? kNull : find_leaf(h, id.cell);
    if (li == kNull || id.slot >= leaves_[li].count) return nullptr;
    return &leaves_[li].items[id.slot];
  }

  /// Writable landmark: unshares the path to its cell. The pointer is valid
  /// until the next call that writes to this map object.
  Landmark* mutate(Handle& h, LandmarkId id) noexcept {
    const std::uint32_t li = find_leaf_for_write(h, id.cell, 0);
    if (li == kNull || id.slot >= leaves_[li].count) return nullptr;
    return &leaves_[li].items[id.slot];
  }

  /// Inserts a cone into the cell of its mean; false when that cell is full.
  bool insert(Handle& h, const Landmark& l, LandmarkId* id = nullptr) noexcept {
    const std::uint32_t k = cell_of(l.mean);
    {
      const std::uint32_t li = h == kNull ? kNull : find_leaf(h, k);
      if (li != kNull && leaves_[li].count >= kCellCapacity) return false;
    }
    const std::uint32_t li = find_leaf_for_write(h, k, +1);
    Leaf& leaf = leaves_[li];
    leaf.items[leaf.count] = l;
    if (id) *id = LandmarkId{k, leaf.count};
    ++leaf.count;
    return true;
  }

  /// Removes a cone (the last cone of its cell takes its slot).
  void erase(Handle& h, LandmarkId id) noexcept {
    {
      const std::uint32_t li = h == kNull ? kNull : find_leaf(h, id.cell);
      if (li == kNull || id.slot >= leaves_[li].count) return;
    }
    const std::uint32_t li = find_leaf_for_write(h, id.cell, -1);
    Leaf& leaf = leaves_[li];
    leaf.items[id.slot] = leaf.items[leaf.count - 1];
    --leaf.count;
  }

  /// Moves a landmark whose mean left its cell (after an EKF update) into the
  /// right cell; returns its new id (unchanged when it stayed). When the new
  /// cell is full the landmark stays where it is (it is still found by box
  /// queries that cover its old cell).
  LandmarkId rehome(Handle& h, LandmarkId id) noexcept {
    const Landmark* l = find(h, id);
    if (!l) return id;
    const std::uint32_t k = cell_of(l->mean);
    if (k == id.cell) return id;
    const Landmark copy = *l;
    LandmarkId nid;
    if (!insert(h, copy, &nid)) return id;
    erase(h, id);
    return nid;
  }

  /// For the cells overlapping [lo, hi]: each cone in the box with need(l)
  /// true is passed to edit(l), which returns false to delete it. Cells in
  /// which no cone needs editing are not copied.
  template <typename Need, typename Edit>
  void edit_box(Handle& h, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Need&& need, Edit&& edit) noexcept {
    if (h == kNull) return;
    long x0 = cell_index(lo.x()), x1 = cell_index(hi.x());
    long y0 = cell_index(lo.y()), y1 = cell_index(hi.y());
    if (x1 - x0 >= kGrid) x1 = x0 + kGrid - 1;
    if (y1 - y0 >= kGrid) y1 = y0 + kGrid - 1;
    auto in_box = [&](const Eigen::Vector2d& m) {
      return m.x() >= lo.x() && m.x() <= hi.x() && m.y() >= lo.y() && m.y() <= hi.y();
    };
    static_assert(kCellCapacity <= 32, "slot mask is 32 bits");
    for (long cy = y0; cy <= y1; ++cy)
      for (long cx = x0; cx <= x1; ++cx) {
        const std::uint32_t k = key(cx, cy);
        std::uint32_t li = find_leaf(h, k);
        if (li == kNull) continue;
        // need() is evaluated once per cone (it may be costly): the slots to
        // edit are remembered in a mask while the cell is still shared.
        std::uint32_t mask = 0;
        for (std::uint32_t s = 0; s < leaves_[li].count; ++s)
          if (in_box(leaves_[li].items[s].mean) && need(static_cast<const Landmark&>(leaves_[li].items[s])))
            mask |= 1u << s;
        if (!mask) continue;
        li = find_leaf_for_write(h, k, 0);
        Leaf& leaf = leaves_[li];
        int removed = 0;
        for (std::uint32_t s = 0; s < leaf.count;) {
          if ((mask >> s & 1u) && !edit(leaf.items[s])) {
            // The last cone takes the slot, with its mark; look at it next.
            const std::uint32_t last = leaf.count - 1;
            leaf.items[s] = leaf.items[last];
            mask = (mask & ~(1u << s)) | ((mask >> last & 1u) << s);
            --leaf.count;
            ++removed;
          } else {
            ++s;
          }
        }
        if (removed) adjust_size(h, k, -removed);
      }
  }

  /// Live pool objects (for tests and the docs' memory figures).
  std::size_t live_inner_nodes() const noexcept { return inner_.size() - free_inner_.size(); }
  std::size_t live_leaves() const noexcept { return leaves_.size() - free_leaves_.size(); }
  std::size_t pool_capacity() const noexcept { return inner_.capacity() + leaves_.capacity(); }

 private:
  struct Inner {
    std::array<std::uint32_t, kBranch> child;
    std::uint32_t size = 0;  // cones below
  };
  struct Leaf {
    std::uint32_t count = 0;
    std::array<Landmark, kCellCapacity> items;
  };

  /// Leaf lookups along a row of cells: neighbouring cells share their
  /// last inner node, so the root-to-parent walk is done once per 16 cells.
  struct LeafCursor {
    std::uint32_t prefix = kNull;
    std::uint32_t parent = kNull;
    std::uint32_t find(const SharedConeMap& m, Handle h, std::uint32_t k) noexcept {
      const std::uint32_t p = k >> kBranchBits;
      if (p != prefix) {
        prefix = p;
        parent = h;
        for (int level = 0; level + 1 < kDepth && parent != kNull; ++level) parent = m.inner_[parent].child[digit(k, level)];
      }
      return parent == kNull ? kNull : m.inner_[parent].child[k & (kBranch - 1)];
    }
  };

  static constexpr long kSmallBox = 16;  // cells
  void prefetch_leaf(std::uint32_t li) const noexcept {
    // The count and the first cones (two cache lines).
#if defined(__GNUC__) || defined(__clang__)
    const char* p = reinterpret_cast<const char*>(&leaves_[li]);
    __builtin_prefetch(p);
    __builtin_prefetch(p + 64);
#else
    (void)li;
#endif
  }

  long cell_index(double v) const noexcept {
    const double c = std::floor(v / cell_);
    // Far-off or non-finite coordinates land in one cell instead of UB.
    return std::isfinite(c) && std::abs(c) < 1e15 ? static_cast<long>(c) : 0;
  }
  static std::uint32_t key(long cx, long cy) noexcept {
    return (static_cast<std::uint32_t>(cy & (kGrid - 1)) << kGridBits) | static_cast<std::uint32_t>(cx & (kGrid - 1));
  }
  static int digit(std::uint32_t k, int level) noexcept {
    return static_cast<int>((k >> (kBranchBits * (kDepth - 1 - level))) & (kBranch - 1));
  }

  std::uint32_t find_leaf(Handle h, std::uint32_t k) const noexcept {
    std::uint32_t n = h;
    for (int level = 0; level < kDepth && n != kNull; ++level) n = inner_[n].child[digit(k, level)];
    return n;
  }

  std::uint32_t alloc_inner() {
    std::uint32_t i;
    if (!free_inner_.empty()) {
      i = free_inner_.back();
      free_inner_.pop_back();
    } else {
      i = static_cast<std::uint32_t>(inner_.size());
      inner_.emplace_back();
      inner_refs_.push_back(0);
    }
    inner_[i].child.fill(kNull);
    inner_refs_[i] = 1;
    inner_[i].size = 0;
    return i;
  }
  std::uint32_t alloc_leaf() {
    std::uint32_t i;
    if (!free_leaves_.empty()) {
      i = free_leaves_.back();
      free_leaves_.pop_back();
    } else {
      i = static_cast<std::uint32_t>(leaves_.size());
      leaves_.emplace_back();
      leaf_refs_.push_back(0);
    }
    leaf_refs_[i] = 1;
    leaves_[i].count = 0;
    return i;
  }

  void release_inner(std::uint32_t n, int level) noexcept {
    if (n == kNull) return;
    FSD_ASSERT(inner_refs_[n] > 0, "SharedConeMap: release of a free node");
    if (--inner_refs_[n] > 0) return;
    for (std::uint32_t c : inner_[n].child) {
      if (c == kNull) continue;
      if (level + 1 < kDepth) release_inner(c, level + 1);
      else release_leaf(c);
    }
    free_inner_.push_back(n);
  }
  void release_leaf(std::uint32_t l) noexcept {
    if (--leaf_refs_[l] == 0) free_leaves_.push_back(l);
  }

  /// Makes the inner node in `slot` exclusively owned (cloning it when shared,
  /// creating it when null) and returns its index.
  std::uint32_t own_inner(std::uint32_t n, int level, bool& created_or_cloned) {
    created_or_cloned = false;
    if (n == kNull) {
      created_or_cloned = true;
      return alloc_inner();
    }
    if (inner_refs_[n] == 1) return n;
    const std::uint32_t c = alloc_inner();
    inner_[c].child = inner_[n].child;
    inner_[c].size = inner_[n].size;
    std::vector<std::uint32_t>& child_refs = level + 1 < kDepth ? inner_refs_ : leaf_refs_;
    for (std::uint32_t ch : inner_[c].child)
      if (ch != kNull) ++child_refs[ch];
    --inner_refs_[n];
    created_or_cloned = true;
    return c;
  }
  std::uint32_t own_leaf(std::uint32_t l) {
    if (l == kNull) return alloc_leaf();
    if (leaf_refs_[l] == 1) return l;
    const std::uint32_t c = alloc_leaf();
    const std::uint32_t n = leaves_[l].count;  // only the used slots
    std::copy_n(leaves_[l].items.begin(), n, leaves_[c].items.begin());
    leaves_[c].count = n;
    --leaf_refs_[l];
    return c;
  }

  /// Path copy down to the leaf of cell k; adds `size_delta` to the cone
  /// counts on the path. Returns the (exclusively owned) leaf.
  std::uint32_t find_leaf_for_write(Handle& h, std::uint32_t k, int size_delta) {
    bool fresh = false;
    h = own_inner(h, 0, fresh);
    std::uint32_t n = h;
    for (int level = 0; level < kDepth; ++level) {
      inner_[n].size = static_cast<std::uint32_t>(static_cast<int>(inner_[n].size) + size_delta);
      const int d = digit(k, level);
      const std::uint32_t child = inner_[n].child[d];
      std::uint32_t owned;
      if (level + 1 < kDepth) owned = own_inner(child, level + 1, fresh);
      else owned = own_leaf(child);
      inner_[n].child[d] = owned;  // re-index: the pools may have grown
      if (level + 1 == kDepth) return owned;
      n = owned;
    }
    return kNull;
  }
  void adjust_size(Handle h, std::uint32_t k, int delta) noexcept {
    // The path is exclusively owned right after find_leaf_for_write.
    std::uint32_t n = h;
    for (int level = 0; level < kDepth && n != kNull; ++level) {
      inner_[n].size = static_cast<std::uint32_t>(static_cast<int>(inner_[n].size) + delta);
      n = inner_[n].child[digit(k, level)];
    }
  }

  template <typename F>
  void visit_all(std::uint32_t n, int level, std::uint32_t prefix, F& f) const {
    if (n == kNull) return;
    for (int d = 0; d < kBranch; ++d) {
      const std::uint32_t c = inner_[n].child[d];
      if (c == kNull) continue;
      const std::uint32_t p = (prefix << kBranchBits) | static_cast<std::uint32_t>(d);
      if (level + 1 < kDepth) {
        visit_all(c, level + 1, p, f);
      } else {
        const Leaf& leaf = leaves_[c];
        for (std::uint32_t s = 0; s < leaf.count; ++s) f(LandmarkId{p, s}, leaf.items[s]);
      }
    }
  }

  double cell_;
  std::vector<Inner> inner_;
  std::vector<std::uint32_t> inner_refs_;
  std::vector<std::uint32_t> free_inner_;
  std::vector<Leaf> leaves_;
  std::vector<std::uint32_t> leaf_refs_;
  std::vector<std::uint32_t> free_leaves_;
};

}  // namespace fsd::slam
