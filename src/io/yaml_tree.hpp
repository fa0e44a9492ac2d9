// SPDX-License-Identifier: MIT
#pragma once
// A YAML document as a compact tree, built from libyaml's event parser: about
// 40 bytes per node plus the scalar text, so memory stays proportional to the
// file (a DOM of reference-counted nodes takes ~100x the file size) and a
// 100 000-cone file parses in ~0.1 s. Aliases refer to their anchored node
// (never copied, so alias bombs stay small). Nesting depth costs heap, not stack.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace fsd::io::detail {

class YamlTree;

/// A view of one node (invalid when a key or index is missing).
class YamlNode {
 public:
  YamlNode() = default;
  YamlNode(const YamlTree* tree, std::uint32_t index) : tree_(tree), index_(index) {}

  explicit operator bool() const noexcept { return tree_ != nullptr; }
  bool is_map() const noexcept;
  bool is_sequence() const noexcept;
  bool is_scalar() const noexcept;
  /// 1-based line where the node starts (0 for an invalid node).
  std::size_t line() const noexcept;
  /// A scalar's text ("" for other nodes).
  std::string_view scalar() const noexcept;
  /// Entries of a sequence, pairs of a map, 0 otherwise.
  std::size_t size() const noexcept;
  /// A map's value for `key` (the first such key).
  YamlNode operator[](std::string_view key) const noexcept;
  /// A sequence's k-th entry.
  YamlNode operator[](std::size_t k) const noexcept;
  /// The entries of a sequence, in order.
  std::vector<YamlNode> items() const;

 private:
  const YamlTree* tree_ = nullptr;
  std::uint32_t index_ = 0;
};

class YamlTree {
 public:
  enum class Kind : std::uint8_t { null, scalar, sequence, map, alias };
  struct Node {
    Kind kind = Kind::null;
    std::uint32_t line = 0;
    std::uint32_t first = kNone;  ///< first child (map: key, value, key, value...)
    std::uint32_t last = kNone;   ///< last child, for appending
    std::uint32_t next = kNone;   ///< next sibling
    std::uint32_t count = 0;      ///< children
    std::uint32_t target = kNone; ///< alias: the anchored node
    std::size_t text = 0;         ///< scalar: offset into text_
    std::size_t length = 0;
  };
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  /// Parses the first document; throws ParseError (line, "invalid YAML: ...").
  explicit YamlTree(std::string_view content);

  YamlNode root() const { return nodes_.empty() ? YamlNode() : YamlNode(this, 0); }
  /// The node itself, aliases followed.
  const Node& node(std::uint32_t i) const { return nodes_[resolve(i)]; }
  /// The node as placed in its parent (an alias is itself here): for sibling links.
  const Node& raw(std::uint32_t i) const { return nodes_[i]; }
  std::uint32_t resolve(std::uint32_t i) const { return nodes_[i].kind == Kind::alias ? nodes_[i].target : i; }
  std::string_view text(const Node& n) const { return std::string_view(text_).substr(n.text, n.length); }

 private:
  friend class YamlBuilder;
  std::vector<Node> nodes_;
  std::string text_;
};

}  // namespace fsd::io::detail
